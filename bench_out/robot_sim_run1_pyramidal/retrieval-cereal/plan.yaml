demo: retrieval
scene: retrieval-test
retarget_x: true
steps:
- primitive: pull
  start:
    xyz: [0.42, -0.385, 0.035]
    quat_xyzw: [0.0, 0.0, 0.0, 1.0]
  goal:
    xyz: [0.42002518600186, -0.07251718600186008, 0.035]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.2696327967336898, 0.5099382632552848, -0.4573032255308563, -2.129892733379036, 0.4015399599608736,
    2.557508205333531, -0.23032656456855616, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0001, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 4.013
- primitive: push
  start:
    xyz: [0.42002518600186, -0.07251718600186008, 0.035]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
  goal:
    xyz: [0.705, -0.07251900000000006, 0.03500000000000001]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, -1.6062488703441816e-16, 1.0]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 1.185
- primitive: pivot
  start:
    xyz: [0.705, -0.07251900000000006, 0.03500000000000001]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, -1.6062488703441816e-16, 1.0]
  goal:
    xyz: [0.765, -0.07252000000000006, 0.09500000000000003]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.07195087556683809, 0.607529943217789, -0.034334562182599546, -2.1111113870135636, 0.154044742708123,
    2.8962290226577747, 0.5376933996040908, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0085, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 5.354
- primitive: grasp
  start:
    xyz: [0.765, -0.07252000000000006, 0.09500000000000003]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
  goal:
    xyz: [0.765, -0.07252000000000006, 0.14500000000000002]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [-0.17581988313592345, 0.8945548567309137, 0.13088976861148574, -1.1155093548813066, -0.11236182734277873,
    2.0034541006389808, 2.3098551098575584, 0.08]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 3.488
diagnostics: {total_solve_ms: 14.04, restarts: 0}
