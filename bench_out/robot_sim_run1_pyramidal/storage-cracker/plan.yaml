demo: storage
scene: storage-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.42, -0.04, 0.030000000000000006]
    quat_xyzw: [0.0, 0.0, 0.6755902076156602, 0.7372773368101239]
  goal:
    xyz: [0.645, -0.039973, 0.029999999999999992]
    quat_xyzw: [1.017133692983325e-21, 9.993995960633307e-22, 0.7071067811865477, 0.7071067811865474]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.78
- primitive: pivot
  start:
    xyz: [0.645, -0.039973, 0.029999999999999992]
    quat_xyzw: [1.017133692983325e-21, 9.993995960633307e-22, 0.7071067811865477, 0.7071067811865474]
  goal:
    xyz: [0.72, -0.03996743899438994, 0.10500000000000002]
    quat_xyzw: [0.5, 0.4999999999999999, 0.4999999999999999, 0.5000000000000001]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.052729817794339044, 0.5003867774171893, -0.003984283768058703, -2.36545881666667, 0.12776931388464535,
    3.046092158148058, 0.6000568758866859, 2.2506129158317387e-11]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0072, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.73
- primitive: pull
  start:
    xyz: [0.72, -0.03996743899438994, 0.10500000000000002]
    quat_xyzw: [0.5000000000000002, 0.4999999999999999, 0.4999999999999999, 0.5000000000000002]
  goal:
    xyz: [0.7199413712521285, 0.24000100000000002, 0.10500000000000005]
    quat_xyzw: [0.49997269252382914, 0.5000273059848556, 0.5000273059848558, 0.4999726925238293]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.025765987503269156, 0.6374533602243415, -0.03916923744382781, -1.4125529471904337, 0.02626013193050511,
    2.0494983682271877, 0.7160511965878019, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.76
diagnostics: {total_solve_ms: 5.27, restarts: 0}
