name: grasping-short-test
description: >
  Occluded grasping of short objects (paper Table II), test scene with the wall at 75 cm. Standing
  against the wall a short object is no taller than the wall, so the gripper cannot reach over it:
  the extra pull makes room between the wall and the object.
wall: {x: 0.75, yaw_deg: 0}
object: camera
initial_pose: {xyz: [0.45, -0.03, 0.0275], rpy_deg: [0, 0, 90]}
goal: {kind: lifted, height: 0.05}
