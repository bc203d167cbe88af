demo: retrieval
scene: retrieval-test
retarget_x: true
steps:
- primitive: pull
  start:
    xyz: [0.42, -0.385, 0.0275]
    quat_xyzw: [0.0, 0.0, 0.0, 1.0]
  goal:
    xyz: [0.42002518600186, -0.07251718600186008, 0.0275]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.2923762005478815, 0.5414858007237496, -0.4297847335387065, -2.1232348772847542, 0.4179222721945318,
    2.584004754140098, -0.24161751161353123, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.559
- primitive: push
  start:
    xyz: [0.42002518600186, -0.07251718600186008, 0.0275]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
  goal:
    xyz: [0.72, -0.07251900000000006, 0.027500000000000007]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, -1.6062488703441816e-16, 1.0]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.691
- primitive: pivot
  start:
    xyz: [0.72, -0.07251900000000006, 0.027500000000000007]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, -1.6062488703441816e-16, 1.0]
  goal:
    xyz: [0.7725000000000001, -0.07252000000000006, 0.08000000000000002]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.068720265898585, 0.6810056604806264, -0.03604670270590627, -1.9904760036202265, 0.1384701091251035,
    2.8493579202826016, 0.5584581939419031, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0091, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.829
- primitive: grasp
  start:
    xyz: [0.7725000000000001, -0.07252000000000006, 0.08000000000000002]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
  goal:
    xyz: [0.7725000000000001, -0.07252000000000006, 0.13]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [-0.1648994699741093, 0.968669638364667, 0.11977658534678444, -1.0601986888392687, -0.10970722040571194,
    2.0231328000210755, 2.307462748960584, 0.065]
  residuals: {grasp_mm: 0.0001, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.8
diagnostics: {total_solve_ms: 7.879, restarts: 0}
