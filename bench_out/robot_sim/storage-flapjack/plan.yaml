demo: storage
scene: storage-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.42, -0.04, 0.022500000000000003]
    quat_xyzw: [0.0, 0.0, 0.6755902076156602, 0.7372773368101239]
  goal:
    xyz: [0.6549999999999999, -0.039973, 0.022499999999999996]
    quat_xyzw: [1.3398502799914972e-21, 2.1779125582349288e-23, 0.7071067811865474, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.85
- primitive: pivot
  start:
    xyz: [0.6549999999999999, -0.039973, 0.022499999999999996]
    quat_xyzw: [1.3398502799914972e-21, 2.1779125582349356e-23, 0.7071067811865474, 0.7071067811865477]
  goal:
    xyz: [0.7275, -0.03996743899438994, 0.09500000000000003]
    quat_xyzw: [0.4999999999999999, 0.5000000000000001, 0.5000000000000001, 0.4999999999999999]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.05005007770583017, 0.5516323450845353, -0.006658873267340731, -2.2911746267442914, 0.11569593846428995,
    3.0230686762484136, 0.613146929435649, 1.0012976506928793e-11]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0075, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 3.217
- primitive: pull
  start:
    xyz: [0.7275, -0.03996743899438994, 0.09500000000000003]
    quat_xyzw: [0.4999999999999999, 0.5000000000000001, 0.5000000000000001, 0.4999999999999999]
  goal:
    xyz: [0.7274418081150765, 0.24000100000000002, 0.09500000000000003]
    quat_xyzw: [0.4999726925238289, 0.5000273059848559, 0.5000273059848559, 0.4999726925238291]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.02683944227946049, 0.6858158264996522, -0.03763709355207105, -1.3839346146087106, 0.02713469619159767,
    2.0692486356389583, 0.7164511064928677, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.006
diagnostics: {total_solve_ms: 6.073, restarts: 0}
