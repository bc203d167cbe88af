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
  robot_q: [-0.2998679030920711, 0.5521441754146291, -0.4207246961088822, -2.1206325402862625, 0.4231048699269597,
    2.5927032865296353, -0.24522148973276237, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.408
- primitive: push
  start:
    xyz: [0.42002518600186, -0.07251718600186008, 0.025]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
  goal:
    xyz: [0.73, -0.07251900000000006, 0.02500000000000001]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, -1.6062488703441816e-16, 1.0]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.722
- primitive: pivot
  start:
    xyz: [0.73, -0.07251900000000006, 0.02500000000000001]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, -1.6062488703441816e-16, 1.0]
  goal:
    xyz: [0.775, -0.07252000000000006, 0.07000000000000002]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.0672479545046219, 0.7258720486769792, -0.0368719890919243, -1.9079278022698083, 0.12765177055777763,
    2.811949502070312, 0.5724831874891666, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0096, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.995
- primitive: grasp
  start:
    xyz: [0.775, -0.07252000000000006, 0.07000000000000002]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
  goal:
    xyz: [0.775, -0.07252000000000006, 0.12000000000000002]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [-0.1595842314019426, 1.0095839758427714, 0.11318367473201893, -1.0380438853542802, -0.10754080562746673,
    2.0423828381778493, 2.306038746405455, 0.060000000000000005]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.872
diagnostics: {total_solve_ms: 7.997, restarts: 0}
