demo: grasping_pivot
scene: grasping-pivot-test
retarget_x: true
steps:
- primitive: pivot
  start:
    xyz: [0.635, 0.06, 0.025]
    quat_xyzw: [0.0, 0.0, 0.7071067811865475, 0.7071067811865476]
  goal:
    xyz: [0.7250000000000001, 0.059963999999999996, 0.11500000000000003]
    quat_xyzw: [0.5000000000000001, 0.4999999999999999, 0.4999999999999999, 0.5000000000000002]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [0.09945543432246987, 0.48910041524542264, -0.008800748730514662, -2.4171230055905246, -0.20259618036318247,
    3.086076456428953, 1.0756531787913162, 1.0807964787434491e-10]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0077, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.742
- primitive: grasp
  start:
    xyz: [0.7250000000000001, 0.059963999999999996, 0.11500000000000003]
    quat_xyzw: [0.5000000000000001, 0.4999999999999999, 0.4999999999999999, 0.5000000000000003]
  goal:
    xyz: [0.7250000000000001, 0.059963999999999996, 0.16500000000000004]
    quat_xyzw: [0.5000000000000001, 0.4999999999999999, 0.4999999999999999, 0.5000000000000003]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [0.21252557635942548, 0.6820935015868035, -0.17477622421198374, -1.3846099970107155, 0.12424539695329744,
    2.0560034549163624, -0.767274390331133, 0.060000000000000005]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.437
diagnostics: {total_solve_ms: 4.179, restarts: 0}
