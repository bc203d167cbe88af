demo: grasping
scene: grasping-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.45, -0.1, 0.035]
    quat_xyzw: [0.0, 0.0, 0.766044443118978, 0.6427876096865394]
  goal:
    xyz: [0.6197678144009235, -0.12534448192599812, 0.035]
    quat_xyzw: [4.454919613884354e-22, -4.113790860256379e-22, 0.6527597524627227, 0.7575649843840494]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.677
- primitive: pivot
  start:
    xyz: [0.6197678144009235, -0.12534448192599812, 0.035]
    quat_xyzw: [4.454919613884354e-22, -4.113790860256379e-22, 0.6527597524627227, 0.7575649843840494]
  goal:
    xyz: [0.7186701122913456, -0.14012066191843256, 0.13499999999999998]
    quat_xyzw: [0.5356793376474424, 0.46157084745204324, 0.46157084745204324, 0.5356793376474422]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.17749222258768518, 0.4228388271236013, -0.0004722103630975343, -2.5107130683523007, 0.2087507575992795,
    3.1140766883453983, 0.5444923260133909, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0066, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.386
- primitive: grasp
  start:
    xyz: [0.7186701122913456, -0.14012066191843256, 0.13499999999999998]
    quat_xyzw: [0.5356793376474425, 0.4615708474520433, 0.4615708474520433, 0.5356793376474424]
  goal:
    xyz: [0.7186701122913456, -0.14012066191843256, 0.185]
    quat_xyzw: [0.5356793376474425, 0.4615708474520433, 0.4615708474520433, 0.5356793376474424]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [0.07939284395813881, 0.6909963823758444, -0.38558240521308573, -1.3062558446538293, 0.26077799664758566,
    1.9481732379111334, -0.9588190028509543, 0.08]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.47
diagnostics: {total_solve_ms: 4.533, restarts: 0}
