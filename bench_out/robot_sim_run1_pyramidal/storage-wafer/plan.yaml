demo: storage
scene: storage-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.42, -0.04, 0.02500000000000001]
    quat_xyzw: [0.0, 0.0, 0.6755902076156602, 0.7372773368101239]
  goal:
    xyz: [0.635, -0.039973, 0.024999999999999994]
    quat_xyzw: [1.017133692983325e-21, 9.993995960633307e-22, 0.7071067811865477, 0.7071067811865474]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.701
- primitive: pivot
  start:
    xyz: [0.635, -0.039973, 0.024999999999999994]
    quat_xyzw: [1.017133692983325e-21, 9.993995960633307e-22, 0.7071067811865477, 0.7071067811865474]
  goal:
    xyz: [0.7250000000000001, -0.03996743899438994, 0.11500000000000003]
    quat_xyzw: [0.4999999999999999, 0.5000000000000001, 0.5000000000000001, 0.4999999999999999]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.05966209534342361, 0.486363787981358, 0.0054786634234731246, -2.4258625439899983, 0.153320602746935,
    3.092566565364001, 0.5746844089407382, 9.56039654210343e-12]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0067, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.564
- primitive: pull
  start:
    xyz: [0.7250000000000001, -0.03996743899438994, 0.11500000000000003]
    quat_xyzw: [0.4999999999999999, 0.5000000000000001, 0.5000000000000001, 0.4999999999999999]
  goal:
    xyz: [0.7249418081299897, 0.24000100000000002, 0.11500000000000003]
    quat_xyzw: [0.4999726925238289, 0.5000273059848559, 0.5000273059848559, 0.4999726925238291]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: top
  robot_q: [-0.02610722251879426, 0.6377358908535059, -0.0393026157666975, -1.3596298802557218, 0.02569360322848815,
    1.9968720144542687, 0.7170865371927314, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0, top_mm: 0.0, top_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.756
diagnostics: {total_solve_ms: 5.021, restarts: 0}
