demo: grasping_pivot
scene: grasping-pivot-test
retarget_x: true
steps:
- primitive: pivot
  start:
    xyz: [0.645, 0.06, 0.03]
    quat_xyzw: [0.0, 0.0, 0.7071067811865475, 0.7071067811865476]
  goal:
    xyz: [0.72, 0.059963999999999996, 0.10500000000000002]
    quat_xyzw: [0.5, 0.5, 0.5, 0.5000000000000001]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground, wall]
    robot_object: antipodal
  robot_q: [0.08323133431532359, 0.50331961858248, 0.0075988471549804, -2.3568260501636997, -0.18383267422713379,
    3.039587247507518, 1.0530699613194077, 3.568073508612605e-11]
  residuals: {ground_mm: 0.0, ground_deg: 0.0, wall_mm: 0.0, wall_deg: 0.0, wall_penetration_mm: 0.0,
    wall_overhang_mm: 0.0, penetration_mm: 0.0, antipodal_mm: 0.0082, antipodal_deg: 0.0, collision_free_mm: 0.0,
    joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 2.516
- primitive: grasp
  start:
    xyz: [0.72, 0.059963999999999996, 0.10500000000000002]
    quat_xyzw: [0.5, 0.5, 0.5, 0.5000000000000002]
  goal:
    xyz: [0.72, 0.059963999999999996, 0.15500000000000003]
    quat_xyzw: [0.5, 0.5, 0.5, 0.5000000000000002]
    pos_tol: 0.02
    rot_tol_deg: 15.0
  contacts:
    object_env: [ground]
    robot_object: grasp
  robot_q: [0.21370554707621378, 0.6866278205831338, -0.1711710875051959, -1.4301012667461004, 0.12587064140886514,
    2.1060307883982707, -0.7690457235194678, 0.06999999999999999]
  residuals: {grasp_mm: 0.0, grasp_deg: 0.0, collision_free_mm: 0.0, joint_limits_deg: 0.0, joint_limits_mm: 0.0}
  solve_ms: 1.411
diagnostics: {total_solve_ms: 3.927, restarts: 0}
