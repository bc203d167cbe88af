demo: storage
scene: storage-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.42, -0.04, 0.02500000000000001]
    quat_xyzw: [0.0, 0.0, 0.6755902076156602, 0.7372773368101239]
  goal:
    xyz: [0.6625000000000001, -0.039973, 0.024999999999999994]
    quat_xyzw: [1.017133692983325e-21, 9.993995960633307e-22, 0.7071067811865477, 0.7071067811865474]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.815
- primitive: pivot
  start:
    xyz: [0.6625000000000001, -0.039973, 0.024999999999999994]
    quat_xyzw: [1.017133692983325e-21, 9.993995960633307e-22, 0.7071067811865477, 0.7071067811865474]
  goal:
    xyz: [0.725, -0.03996743899438994, 0.08750000000000002]
    quat_xyzw: [0.5, 0.4999999999999999, 0.4999999999999999, 0.5000000000000001]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.047368968456120014, 0.5681688978832078, -0.010041967121530673, -2.2418343997297243, 0.10345427974818588,
    2.9903259564373705, 0.6259959955517972, 3.012097215473881e-12]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0078, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 3.02
- primitive: pull
  start:
    xyz: [0.725, -0.03996743899438994, 0.08750000000000002]
    quat_xyzw: [0.5000000000000002, 0.4999999999999999, 0.4999999999999999, 0.5000000000000002]
  goal:
    xyz: [0.7249423542645992, 0.24000100000000002, 0.08750000000000004]
    quat_xyzw: [0.49997269252382914, 0.5000273059848556, 0.5000273059848558, 0.4999726925238293]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.026924857589300345, 0.6938813551099361, -0.037216080919101266, -1.4102024412159249, 0.027627378792527194,
    2.103576256720445, 0.71582189000075, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.051
diagnostics: {total_solve_ms: 5.886, restarts: 0}
