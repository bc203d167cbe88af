demo: grasping_pivot
scene: grasping-pivot-test
retarget_x: true
steps:
- primitive: pivot
  start:
    xyz: [0.6625, 0.06, 0.025]
    quat_xyzw: [0.0, 0.0, 0.7071067811865475, 0.7071067811865476]
  goal:
    xyz: [0.725, 0.059963999999999996, 0.08750000000000002]
    quat_xyzw: [0.4999999999999999, 0.5, 0.5000000000000001, 0.4999999999999999]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [0.07239334320672285, 0.5711589201447208, 0.018067027017832155, -2.233729685130471, -0.15580298114110436,
    2.984260433599582, 1.0207055845720783, 8.66447710918148e-12]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0087, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.645
- primitive: grasp
  start:
    xyz: [0.725, 0.059963999999999996, 0.08750000000000002]
    quat_xyzw: [0.4999999999999998, 0.5000000000000001, 0.5000000000000002, 0.4999999999999998]
  goal:
    xyz: [0.725, 0.059963999999999996, 0.1375]
    quat_xyzw: [0.4999999999999998, 0.5000000000000001, 0.5000000000000002, 0.4999999999999998]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [-0.12529603504110112, 0.762700541230114, 0.2751799350631759, -1.4135947902160326, -0.22554684273990103,
    2.145397014149201, 2.556324401601837, 0.060000000000000005]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.42
diagnostics: {total_solve_ms: 4.065, restarts: 0}
