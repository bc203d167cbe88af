demo: grasping
scene: grasping-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.45, -0.1, 0.025]
    quat_xyzw: [0.0, 0.0, 0.766044443118978, 0.6427876096865394]
  goal:
    xyz: [0.6395481316681619, -0.12830067014859034, 0.025]
    quat_xyzw: [4.454919613884352e-22, -4.113790860256381e-22, 0.6527597524627223, 0.7575649843840497]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.843
- primitive: pivot
  start:
    xyz: [0.6395481316681619, -0.12830067014859034, 0.025]
    quat_xyzw: [4.454919613884353e-22, -4.113790860256381e-22, 0.6527597524627223, 0.7575649843840496]
  goal:
    xyz: [0.7285602709249647, -0.14159875602972866, 0.11499999999999999]
    quat_xyzw: [0.5356793376474426, 0.4615708474520431, 0.461570847452043, 0.5356793376474426]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.16557170410942187, 0.509367371449779, -0.01638993611763186, -2.372854325055465, 0.1746928955555494,
    3.062156903424875, 0.5785063635581661, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0071, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 4.299
- primitive: grasp
  start:
    xyz: [0.7285602709249647, -0.14159875602972866, 0.11499999999999999]
    quat_xyzw: [0.5356793376474427, 0.4615708474520431, 0.461570847452043, 0.5356793376474426]
  goal:
    xyz: [0.7285602709249647, -0.14159875602972866, 0.16499999999999998]
    quat_xyzw: [0.5356793376474427, 0.4615708474520431, 0.461570847452043, 0.5356793376474426]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [0.05446228825564264, 0.7632051527583019, -0.3555572136050088, -1.2829717841890074, 0.26783318799441197,
    2.000080636577206, -0.9584746008105554, 0.060000000000000005]
  residuals: {grasp_mm: 0.0001, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.298
diagnostics: {total_solve_ms: 7.44, restarts: 0}
