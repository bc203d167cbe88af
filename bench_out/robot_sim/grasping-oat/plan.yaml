demo: grasping
scene: grasping-test
retarget_x: true
steps:
- primitive: push
  start:
    xyz: [0.45, -0.1, 0.0275]
    quat_xyzw: [0.0, 0.0, 0.766044443118978, 0.6427876096865394]
  goal:
    xyz: [0.6543833696185907, -0.1305178113155345, 0.0275]
    quat_xyzw: [4.454919613884352e-22, -4.113790860256381e-22, 0.6527597524627223, 0.7575649843840497]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: none
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0}
  solve_ms: 0.76
- primitive: pivot
  start:
    xyz: [0.6543833696185907, -0.1305178113155345, 0.0275]
    quat_xyzw: [4.454919613884353e-22, -4.113790860256381e-22, 0.6527597524627223, 0.7575649843840496]
  goal:
    xyz: [0.72608773126656, -0.14122923250190464, 0.09999999999999999]
    quat_xyzw: [0.5356793376474424, 0.46157084745204324, 0.46157084745204324, 0.5356793376474422]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [-0.1510205799127524, 0.5478496797773112, -0.03254100426374089, -2.274002356399908, 0.16096271120998443,
    3.001187548514461, 0.595940532952822, 0.0]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0077, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.75
- primitive: grasp
  start:
    xyz: [0.72608773126656, -0.14122923250190464, 0.09999999999999999]
    quat_xyzw: [0.5356793376474425, 0.4615708474520433, 0.4615708474520433, 0.5356793376474424]
  goal:
    xyz: [0.72608773126656, -0.14122923250190464, 0.15]
    quat_xyzw: [0.5356793376474425, 0.4615708474520433, 0.4615708474520433, 0.5356793376474424]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [0.05021042947217111, 0.7850090663297771, -0.3406761215209018, -1.3225628834118313, 0.27119868767888294,
    2.0623436575361462, -0.9630243633633726, 0.065]
  residuals: {grasp_mm: 0.0001, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.613
diagnostics: {total_solve_ms: 5.123, restarts: 0}
