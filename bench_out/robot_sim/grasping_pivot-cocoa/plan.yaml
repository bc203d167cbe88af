demo: grasping_pivot
scene: grasping-pivot-test
retarget_x: true
steps:
- primitive: pivot
  start:
    xyz: [0.66, 0.06, 0.0325]
    quat_xyzw: [0.0, 0.0, 0.7071067811865475, 0.7071067811865476]
  goal:
    xyz: [0.7175, 0.059963999999999996, 0.09000000000000002]
    quat_xyzw: [0.5, 0.4999999999999999, 0.5, 0.5]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [0.07103651479019125, 0.543042025387873, 0.020167406177106707, -2.257831585601462, -0.15676024924898177,
    2.980190713605883, 1.022132491758066, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0088, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.973
- primitive: grasp
  start:
    xyz: [0.7175, 0.059963999999999996, 0.09000000000000002]
    quat_xyzw: [0.5000000000000001, 0.4999999999999999, 0.5, 0.5000000000000001]
  goal:
    xyz: [0.7175, 0.059963999999999996, 0.14]
    quat_xyzw: [0.5000000000000001, 0.4999999999999999, 0.5, 0.5000000000000001]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [0.20902167947846836, 0.7164062240608776, -0.16165203212594448, -1.4596351672215708, 0.1279674905180409,
    2.165731635786747, -0.770737801398567, 0.075]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.674
diagnostics: {total_solve_ms: 4.647, restarts: 0}
