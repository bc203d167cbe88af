demo: avoidance
scene: avoidance-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.31, 0.24, 0.027500000000000007]
    quat_xyzw: [0.0, 0.0, 0.06975647374412533, 0.9975640502598242]
  goal:
    xyz: [0.6400127500075001, 0.239999, 0.027500000000000014]
    quat_xyzw: [-6.7807449144926465e-22, -1.2462563346092377e-22, 0.06963823696121432, 0.9975723111398661]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0}
  solve_ms: 0.551
- primitive: push
  start:
    xyz: [0.6400127500075001, 0.239999, 0.027500000000000014]
    quat_xyzw: [-6.7807449144926465e-22, -1.2462563346092377e-22, 0.06963823696121432, 0.9975723111398661]
  goal:
    xyz: [0.64004, -0.08999100000000002, 0.027500000000000007]
    quat_xyzw: [-4.304119408552634e-22, -4.0139907729276787e-22, 0.06953491305883877, 0.997579518567768]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, penetration_mm: 0.0}
  solve_ms: 0.397
diagnostics: {total_solve_ms: 0.948, restarts: 0}
