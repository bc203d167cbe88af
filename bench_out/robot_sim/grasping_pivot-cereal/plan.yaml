demo: grasping_pivot
scene: grasping-pivot-test
retarget_x: true
steps:
- primitive: pivot
  start:
    xyz: [0.615, 0.06, 0.035]
    quat_xyzw: [0.0, 0.0, 0.7071067811865475, 0.7071067811865476]
  goal:
    xyz: [0.715, 0.059963999999999996, 0.13500000000000004]
    quat_xyzw: [0.5, 0.5, 0.5000000000000001, 0.5]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [0.12226536501345785, 0.4041509608705194, -0.03454350240686207, -2.5509739581226434, -0.25992758091645957,
    3.1356521585745347, 1.133840660363743, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0073, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 4.131
- primitive: grasp
  start:
    xyz: [0.715, 0.059963999999999996, 0.13500000000000004]
    quat_xyzw: [0.5, 0.5, 0.5000000000000001, 0.5]
  goal:
    xyz: [0.715, 0.059963999999999996, 0.18500000000000005]
    quat_xyzw: [0.5, 0.5, 0.5000000000000001, 0.5]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [-0.1627178848317174, 0.6241863809023127, 0.32862288286321484, -1.4019692460642867, -0.20819667113284945,
    1.9921050743457114, 2.549594355770588, 0.08]
  residuals: {grasp_mm: 0.0001, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.593
diagnostics: {total_solve_ms: 6.724, restarts: 0}
