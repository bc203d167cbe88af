demo: grasping_pivot
scene: grasping-pivot-test
retarget_x: true
steps:
- primitive: pivot
  start:
    xyz: [0.65, 0.06, 0.0275]
    quat_xyzw: [0.0, 0.0, 0.7071067811865475, 0.7071067811865476]
  goal:
    xyz: [0.7225, 0.059963999999999996, 0.10000000000000003]
    quat_xyzw: [0.5, 0.5, 0.5, 0.5000000000000001]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [0.08042289810498626, 0.5254204648288358, 0.010347883801277644, -2.3213138181601405, -0.17497056093176172,
    3.026157329546695, 1.0432172403035715, 2.799656140590409e-11]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0083, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.797
- primitive: grasp
  start:
    xyz: [0.7225, 0.059963999999999996, 0.10000000000000003]
    quat_xyzw: [0.5, 0.5, 0.5, 0.5000000000000002]
  goal:
    xyz: [0.7225, 0.059963999999999996, 0.15000000000000002]
    quat_xyzw: [0.5, 0.5, 0.5, 0.5000000000000002]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [0.20919243601384394, 0.7074385919349062, -0.16638724538510188, -1.4209592446727164, 0.1263728513549299,
    2.1179725937442644, -0.7691636938425117, 0.065]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.523
diagnostics: {total_solve_ms: 4.32, restarts: 0}
