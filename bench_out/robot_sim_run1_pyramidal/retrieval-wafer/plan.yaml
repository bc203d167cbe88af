demo: retrieval
scene: retrieval-test
retarget_x: true
steps:
- primitive: pull
  start:
    xyz: [0.42, -0.385, 0.025]
    quat_xyzw: [0.0, 0.0, 0.0, 1.0]
  goal:
    xyz: [0.42002518600186, -0.07251718600186008, 0.025]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.2998679030920706, 0.5521441754146289, -0.4207246961088825, -2.120632540286263, 0.4231048699269601,
    2.5927032865296353, -0.2452214897327628, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 3.538
- primitive: push
  start:
    xyz: [0.42002518600186, -0.07251718600186008, 0.025]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
  goal:
    xyz: [0.725, -0.07251900000000006, 0.02500000000000001]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, -1.6062488703441816e-16, 1.0]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 1.071
- primitive: pivot
  start:
    xyz: [0.725, -0.07251900000000006, 0.02500000000000001]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, -1.6062488703441816e-16, 1.0]
  goal:
    xyz: [0.775, -0.07252000000000006, 0.07500000000000001]
    quat_xyzw: [1.986979616640353e-16, 0.7071067811865474, -1.9864080863307697e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.0683470551769367, 0.706143139077778, -0.03602681119437338, -1.9485561856520157, 0.13290410536789488,
    2.8327190111885114, 0.5655250082507177, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0093, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 4.564
- primitive: grasp
  start:
    xyz: [0.775, -0.07252000000000006, 0.07500000000000001]
    quat_xyzw: [1.986979616640353e-16, 0.7071067811865474, -1.9864080863307697e-16, 0.7071067811865477]
  goal:
    xyz: [0.775, -0.07252000000000006, 0.125]
    quat_xyzw: [1.986979616640353e-16, 0.7071067811865474, -1.9864080863307697e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [0.04333822401166433, 1.0064808628262394, -0.23547443759099884, -1.0348039505588602, 0.2205111623533658,
    2.0189188446125224, -0.9665010480110922, 0.060000000000000005]
  residuals: {grasp_mm: 0.0001, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.947
diagnostics: {total_solve_ms: 12.12, restarts: 0}
