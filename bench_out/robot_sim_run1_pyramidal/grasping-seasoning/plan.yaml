demo: grasping
scene: grasping-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.45, -0.1, 0.025]
    quat_xyzw: [0.0, 0.0, 0.766044443118978, 0.6427876096865394]
  goal:
    xyz: [0.6667460679106146, -0.13236542895465464, 0.025]
    quat_xyzw: [4.454919613884351e-22, -4.1137908602563806e-22, 0.6527597524627223, 0.7575649843840497]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.754
- primitive: pivot
  start:
    xyz: [0.6667460679106146, -0.13236542895465464, 0.025]
    quat_xyzw: [4.454919613884351e-22, -4.113790860256381e-22, 0.6527597524627223, 0.7575649843840496]
  goal:
    xyz: [0.7285602709249647, -0.14159875602972866, 0.08749999999999998]
    quat_xyzw: [0.5356793376474426, 0.4615708474520431, 0.461570847452043, 0.5356793376474426]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.14484923092102372, 0.5950570333678797, -0.03989489870971284, -2.1838423294625735, 0.15176079822815955,
    2.957946605466115, 0.6079788385738167, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0082, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.799
- primitive: grasp
  start:
    xyz: [0.7285602709249647, -0.14159875602972866, 0.08749999999999998]
    quat_xyzw: [0.5356793376474427, 0.4615708474520431, 0.461570847452043, 0.5356793376474426]
  goal:
    xyz: [0.7285602709249647, -0.14159875602972866, 0.13749999999999998]
    quat_xyzw: [0.5356793376474427, 0.4615708474520431, 0.461570847452043, 0.5356793376474426]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [0.037627696813921405, 0.8243582886061412, -0.32299997752974213, -1.3172670417975492, 0.273093221296062,
    2.0985345152734283, -0.9630305862984755, 0.060000000000000005]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.629
diagnostics: {total_solve_ms: 5.182, restarts: 0}
