demo: storage
scene: storage-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.42, -0.04, 0.03250000000000001]
    quat_xyzw: [0.0, 0.0, 0.6755902076156602, 0.7372773368101239]
  goal:
    xyz: [0.66, -0.039973, 0.032499999999999994]
    quat_xyzw: [1.017133692983325e-21, 9.993995960633307e-22, 0.7071067811865477, 0.7071067811865474]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.703
- primitive: pivot
  start:
    xyz: [0.66, -0.039973, 0.032499999999999994]
    quat_xyzw: [1.017133692983325e-21, 9.993995960633307e-22, 0.7071067811865477, 0.7071067811865474]
  goal:
    xyz: [0.7175, -0.03996743899438994, 0.09000000000000002]
    quat_xyzw: [0.4999999999999999, 0.5000000000000001, 0.5000000000000001, 0.4999999999999999]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.04735302330271662, 0.5399593814608654, -0.010786898212981733, -2.2660083493993586, 0.10247288204031499,
    2.9863110261139743, 0.6262924683631681, 3.402615916490901e-12]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0079, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.476
- primitive: pull
  start:
    xyz: [0.7175, -0.03996743899438994, 0.09000000000000002]
    quat_xyzw: [0.4999999999999999, 0.5000000000000001, 0.5000000000000001, 0.4999999999999999]
  goal:
    xyz: [0.7174420812420339, 0.24000100000000002, 0.09000000000000002]
    quat_xyzw: [0.4999726925238289, 0.5000273059848559, 0.5000273059848559, 0.4999726925238291]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.02594929132134602, 0.6614876093129065, -0.03838415352664241, -1.4520218014183772, 0.02752364233979407,
    2.112984818239579, 0.7149499611647745, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.668
diagnostics: {total_solve_ms: 4.847, restarts: 0}
