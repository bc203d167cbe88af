demo: grasping
scene: grasping-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.45, -0.1, 0.03]
    quat_xyzw: [0.0, 0.0, 0.766044443118978, 0.6427876096865394]
  goal:
    xyz: [0.649438290301781, -0.12977876425988644, 0.03]
    quat_xyzw: [4.454919613884352e-22, -4.1137908602563797e-22, 0.6527597524627223, 0.7575649843840495]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.792
- primitive: pivot
  start:
    xyz: [0.649438290301781, -0.12977876425988644, 0.03]
    quat_xyzw: [4.454919613884353e-22, -4.1137908602563797e-22, 0.6527597524627224, 0.7575649843840496]
  goal:
    xyz: [0.7236151916081551, -0.1408597089740806, 0.10499999999999997]
    quat_xyzw: [0.5356793376474424, 0.46157084745204324, 0.46157084745204324, 0.5356793376474422]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.1527987648574432, 0.5253237466195357, -0.030324374253855615, -2.3104889991810875, 0.16538517668345876,
    3.015239224674355, 0.5907077102326034, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0076, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.726
- primitive: grasp
  start:
    xyz: [0.7236151916081551, -0.1408597089740806, 0.10499999999999997]
    quat_xyzw: [0.5356793376474425, 0.4615708474520433, 0.4615708474520433, 0.5356793376474424]
  goal:
    xyz: [0.7236151916081551, -0.1408597089740806, 0.15499999999999997]
    quat_xyzw: [0.5356793376474425, 0.4615708474520433, 0.4615708474520433, 0.5356793376474424]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [0.05732649190723106, 0.764666175030625, -0.34887679628801505, -1.3328226363349376, 0.2701378597044997,
    2.0512103833760853, -0.9636984934192772, 0.06999999999999999]
  residuals: {grasp_mm: 0.0001, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.532
diagnostics: {total_solve_ms: 5.05, restarts: 0}
