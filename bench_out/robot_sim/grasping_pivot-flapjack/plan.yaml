demo: grasping_pivot
scene: grasping-pivot-test
retarget_x: true
steps:
- primitive: pivot
  start:
    xyz: [0.655, 0.06, 0.0225]
    quat_xyzw: [0.0, 0.0, 0.7071067811865475, 0.7071067811865476]
  goal:
    xyz: [0.7274999999999999, 0.059963999999999996, 0.09500000000000003]
    quat_xyzw: [0.5, 0.5, 0.5000000000000001, 0.5]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [0.07956780113348244, 0.5544988413333201, 0.011031118728860133, -2.2829518654929704, -0.16643963183866967,
    3.016921290603052, 1.0340221873144546, 3.3904492471597215e-11]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0084, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.812
- primitive: grasp
  start:
    xyz: [0.7274999999999999, 0.059963999999999996, 0.09500000000000003]
    quat_xyzw: [0.5, 0.5, 0.5000000000000001, 0.5]
  goal:
    xyz: [0.7274999999999999, 0.059963999999999996, 0.14500000000000002]
    quat_xyzw: [0.5, 0.5, 0.5000000000000001, 0.5]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [-0.12754864787858905, 0.7518493667700175, 0.2816744730395186, -1.392496925855156, -0.22350800041761534,
    2.113120796533563, 2.553727526157323, 0.055]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.581
diagnostics: {total_solve_ms: 4.393, restarts: 0}
