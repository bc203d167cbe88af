demo: grasping
scene: grasping-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.45, -0.1, 0.0225]
    quat_xyzw: [0.0, 0.0, 0.766044443118978, 0.6427876096865394]
  goal:
    xyz: [0.6593284489354002, -0.13125685837118256, 0.0225]
    quat_xyzw: [4.454919613884351e-22, -4.1137908602563806e-22, 0.6527597524627223, 0.7575649843840497]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 1.555
- primitive: pivot
  start:
    xyz: [0.6593284489354002, -0.13125685837118256, 0.0225]
    quat_xyzw: [4.454919613884351e-22, -4.113790860256381e-22, 0.6527597524627223, 0.7575649843840496]
  goal:
    xyz: [0.7310328105833696, -0.1419682795575527, 0.09499999999999999]
    quat_xyzw: [0.5356793376474424, 0.46157084745204324, 0.46157084745204324, 0.5356793376474422]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.1510515021521756, 0.5771832478717942, -0.03286447929280699, -2.234670481429846, 0.15660594686389584,
    2.991166418839889, 0.600864116411155, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0078, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 5.396
- primitive: grasp
  start:
    xyz: [0.7310328105833696, -0.1419682795575527, 0.09499999999999999]
    quat_xyzw: [0.5356793376474425, 0.4615708474520433, 0.4615708474520433, 0.5356793376474424]
  goal:
    xyz: [0.7310328105833696, -0.1419682795575527, 0.145]
    quat_xyzw: [0.5356793376474425, 0.4615708474520433, 0.4615708474520433, 0.5356793376474424]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [0.039173082533813006, 0.8152807680245094, -0.33038347453828976, -1.2940405765886223, 0.2716760592095609,
    2.065761624614607, -0.9603806985817696, 0.055]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 3.319
diagnostics: {total_solve_ms: 10.27, restarts: 0}
