demo: storage
scene: storage-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.42, -0.04, 0.03500000000000001]
    quat_xyzw: [0.0, 0.0, 0.6755902076156602, 0.7372773368101239]
  goal:
    xyz: [0.615, -0.039973, 0.034999999999999996]
    quat_xyzw: [1.017133692983325e-21, 9.993995960633307e-22, 0.7071067811865477, 0.7071067811865474]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.711
- primitive: pivot
  start:
    xyz: [0.615, -0.039973, 0.034999999999999996]
    quat_xyzw: [1.017133692983325e-21, 9.993995960633307e-22, 0.7071067811865477, 0.7071067811865474]
  goal:
    xyz: [0.7150000000000001, -0.03996743899438994, 0.13500000000000004]
    quat_xyzw: [0.4999999999999999, 0.5000000000000001, 0.5000000000000001, 0.4999999999999999]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.07280006333577248, 0.4012673220139467, 0.024352386302288424, -2.560680712070209, 0.20836942905614148,
    3.1427533758448005, 0.5225509655999949, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0062, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.469
- primitive: pull
  start:
    xyz: [0.7150000000000001, -0.03996743899438994, 0.13500000000000004]
    quat_xyzw: [0.4999999999999999, 0.5000000000000001, 0.5000000000000001, 0.4999999999999999]
  goal:
    xyz: [0.7149396236512044, 0.24000100000000002, 0.13500000000000004]
    quat_xyzw: [0.4999726925238289, 0.5000273059848559, 0.5000273059848559, 0.4999726925238291]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.025028799464065943, 0.5704822181109256, -0.041323431786036584, -1.3663592998396878, 0.023890611599790567,
    1.936358112129423, 0.7170424201288457, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.634
diagnostics: {total_solve_ms: 4.814, restarts: 0}
