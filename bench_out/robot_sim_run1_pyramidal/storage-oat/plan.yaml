demo: storage
scene: storage-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.42, -0.04, 0.027500000000000007]
    quat_xyzw: [0.0, 0.0, 0.6755902076156602, 0.7372773368101239]
  goal:
    xyz: [0.6499999999999999, -0.039973, 0.027499999999999993]
    quat_xyzw: [1.3398502799914972e-21, 2.1779125582349288e-23, 0.7071067811865474, 0.7071067811865477]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.759
- primitive: pivot
  start:
    xyz: [0.6499999999999999, -0.039973, 0.027499999999999993]
    quat_xyzw: [1.3398502799914972e-21, 2.1779125582349356e-23, 0.7071067811865474, 0.7071067811865477]
  goal:
    xyz: [0.7225, -0.03996743899438994, 0.10000000000000003]
    quat_xyzw: [0.4999999999999999, 0.5000000000000001, 0.5000000000000001, 0.4999999999999999]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.051312307531423566, 0.5224955751862121, -0.005655399824307493, -2.3297656604175114, 0.12027208373676108,
    3.0325194564050997, 0.6078660812252552, 1.46506470728678e-11]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0073, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.807
- primitive: pull
  start:
    xyz: [0.7225, -0.03996743899438994, 0.10000000000000003]
    quat_xyzw: [0.4999999999999999, 0.5000000000000001, 0.5000000000000001, 0.4999999999999999]
  goal:
    xyz: [0.7224412620102934, 0.24000100000000002, 0.10000000000000003]
    quat_xyzw: [0.4999726925238289, 0.5000273059848559, 0.5000273059848559, 0.4999726925238291]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.026085131188792205, 0.6567848058914093, -0.038647210056672716, -1.4065628935476766, 0.026769576446019055,
    2.062837306720119, 0.7160513448085599, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.841
diagnostics: {total_solve_ms: 5.407, restarts: 0}
