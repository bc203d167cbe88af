demo: grasping
scene: grasping-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.45, -0.1, 0.0325]
    quat_xyzw: [0.0, 0.0, 0.766044443118978, 0.6427876096865394]
  goal:
    xyz: [0.6642735282522098, -0.1319959054268306, 0.0325]
    quat_xyzw: [4.454919613884352e-22, -4.1137908602563797e-22, 0.6527597524627223, 0.7575649843840495]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.737
- primitive: pivot
  start:
    xyz: [0.6642735282522098, -0.1319959054268306, 0.0325]
    quat_xyzw: [4.454919613884353e-22, -4.1137908602563797e-22, 0.6527597524627224, 0.7575649843840496]
  goal:
    xyz: [0.7211426519497502, -0.14049018544625658, 0.08999999999999998]
    quat_xyzw: [0.5356793376474426, 0.4615708474520431, 0.461570847452043, 0.5356793376474426]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.14215109076518576, 0.5671839439817096, -0.0428005677688701, -2.208355388642794, 0.15264723531161195,
    2.9545153780938724, 0.60695717745091, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0083, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.467
- primitive: grasp
  start:
    xyz: [0.7211426519497502, -0.14049018544625658, 0.08999999999999998]
    quat_xyzw: [0.5356793376474427, 0.4615708474520431, 0.461570847452043, 0.5356793376474426]
  goal:
    xyz: [0.7211426519497502, -0.14049018544625658, 0.13999999999999999]
    quat_xyzw: [0.5356793376474427, 0.4615708474520431, 0.461570847452043, 0.5356793376474426]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [0.050523313782560884, 0.7910944659756136, -0.3321936792525932, -1.3647087308476085, 0.27379349758489446,
    2.1108128399352277, -0.9678756607931785, 0.075]
  residuals: {grasp_mm: 0.0001, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.437
diagnostics: {total_solve_ms: 4.641, restarts: 0}
