name: push-pivot-demo
description: >
  Push-pivot (issue 28, a composition beyond Table I), demo scene: push the object from open floor
  flush against the wall, then pivot it upright against the wall. The task ends standing at the
  wall (no grasp), so success is the last demo key pose after retargeting. Wall and start as in
  the grasping demo.
wall: {x: 0.75, yaw_deg: 0}
object: cracker
initial_pose: {xyz: [0.42, 0.02, 0.03], rpy_deg: [0, 0, 90]}
