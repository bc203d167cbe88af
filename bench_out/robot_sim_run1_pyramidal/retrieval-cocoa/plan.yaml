demo: retrieval
scene: retrieval-test
retarget_x: true
steps:
- primitive: pull
  start:
    xyz: [0.42, -0.385, 0.0325]
    quat_xyzw: [0.0, 0.0, 0.0, 1.0]
  goal:
    xyz: [0.42002518600186, -0.07251718600186008, 0.0325]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.2772512750282889, 0.5203840411598643, -0.4480836604273878, -2.1278655643094395, 0.40713971448739694,
    2.566405523996681, -0.23417028484463512, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0001, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.379
- primitive: push
  start:
    xyz: [0.42002518600186, -0.07251718600186008, 0.0325]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
  goal:
    xyz: [0.7275, -0.07251900000000006, 0.03250000000000001]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, -1.6062488703441816e-16, 1.0]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.623
- primitive: pivot
  start:
    xyz: [0.7275, -0.07251900000000006, 0.03250000000000001]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, -1.6062488703441816e-16, 1.0]
  goal:
    xyz: [0.7675000000000001, -0.07252000000000006, 0.07250000000000001]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.06543655720984755, 0.6984696525042101, -0.03922143169317522, -1.9349197761694843, 0.13006083369573546,
    2.8114267220951352, 0.5697168593461581, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0096, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.637
- primitive: grasp
  start:
    xyz: [0.7675000000000001, -0.07252000000000006, 0.07250000000000001]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
  goal:
    xyz: [0.7675000000000001, -0.07252000000000006, 0.12250000000000001]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [-0.16686254674764914, 0.9640356299979905, 0.11714074257173988, -1.1081029294649862, -0.1093610327042595,
    2.0664026942522, 2.308502703855917, 0.075]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.228
diagnostics: {total_solve_ms: 7.867, restarts: 0}
