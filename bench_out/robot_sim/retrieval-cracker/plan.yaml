demo: retrieval
scene: retrieval-test
retarget_x: true
steps:
- primitive: pull
  start:
    xyz: [0.42, -0.385, 0.03]
    quat_xyzw: [0.0, 0.0, 0.0, 1.0]
  goal:
    xyz: [0.42002518600186, -0.07251718600186008, 0.03]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.2848348465041703, 0.5308993619947693, -0.43890757819149223, -2.1256462866563086, 0.4126005945005684,
    2.5752383597403283, -0.2379339088783566, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0001, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.014
- primitive: push
  start:
    xyz: [0.42002518600186, -0.07251718600186008, 0.03]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
  goal:
    xyz: [0.7210000000000001, -0.07251900000000006, 0.030000000000000006]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, 2.834642970144698e-16, 1.0]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.638
- primitive: pivot
  start:
    xyz: [0.7210000000000001, -0.07251900000000006, 0.030000000000000006]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, 2.834642970144698e-16, 1.0]
  goal:
    xyz: [0.77, -0.07252000000000006, 0.07900000000000001]
    quat_xyzw: [-1.1531330309816072e-16, 0.7071067811865474, 1.153680609365545e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.06759918528887383, 0.6788854709842107, -0.037258867383871665, -1.984787417800745, 0.137232915433675,
    2.8415531157738694, 0.5602093576647011, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0092, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.412
- primitive: grasp
  start:
    xyz: [0.77, -0.07252000000000006, 0.07900000000000001]
    quat_xyzw: [-1.1531330309816072e-16, 0.7071067811865474, 1.153680609365545e-16, 0.7071067811865477]
  goal:
    xyz: [0.77, -0.07252000000000006, 0.129]
    quat_xyzw: [-1.1531330309816072e-16, 0.7071067811865474, 1.153680609365545e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [-0.16682064571784927, 0.95843274915363, 0.12007613657251713, -1.0840316523591718, -0.10993252000797434,
    2.0366270194906124, 2.3081539260168933, 0.06999999999999999]
  residuals: {grasp_mm: 0.0001, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.575
diagnostics: {total_solve_ms: 6.639, restarts: 0}
