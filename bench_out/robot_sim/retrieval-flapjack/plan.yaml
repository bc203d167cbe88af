demo: retrieval
scene: retrieval-test
retarget_x: true
steps:
- primitive: pull
  start:
    xyz: [0.42, -0.385, 0.0225]
    quat_xyzw: [0.0, 0.0, 0.0, 1.0]
  goal:
    xyz: [0.42002518600186, -0.07251718600186008, 0.0225]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.307302884066577, 0.5628758950223259, -0.4117367028978128, -2.117839294808449, 0.42814894003529325,
    2.6013317336807718, -0.2487463724839841, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.148
- primitive: push
  start:
    xyz: [0.42002518600186, -0.07251718600186008, 0.0225]
    quat_xyzw: [5.131224550079875e-22, 1.9842988765779205e-22, -0.00015200219775748182, 0.9999999884476659]
  goal:
    xyz: [0.725, -0.07251900000000006, 0.022500000000000003]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, -1.6062488703441816e-16, 1.0]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.603
- primitive: pivot
  start:
    xyz: [0.725, -0.07251900000000006, 0.022500000000000003]
    quat_xyzw: [-8.279990116246671e-23, 1.030341313305231e-22, -1.6062488703441816e-16, 1.0]
  goal:
    xyz: [0.7775000000000001, -0.07252000000000006, 0.07500000000000001]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.06920499214569242, 0.7120424065020685, -0.035041938476061324, -1.946278734970849, 0.13284694528862856,
    2.83636237100836, 0.5653730888695531, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0093, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.622
- primitive: grasp
  start:
    xyz: [0.7775000000000001, -0.07252000000000006, 0.07500000000000001]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
  goal:
    xyz: [0.7775000000000001, -0.07252000000000006, 0.125]
    quat_xyzw: [-1.1532052949433823e-16, 0.7071067811865474, 1.1537768310367794e-16, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [-0.1588814065459184, 1.009285385253552, 0.115211373712795, -1.0123814757944583, -0.10804466568938621,
    2.0163860768324593, 2.305568483568671, 0.055]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.928
diagnostics: {total_solve_ms: 7.301, restarts: 0}
