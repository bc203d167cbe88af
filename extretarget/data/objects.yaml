# The paper's 13 objects as boxes: extents [x, y, z] in the object frame, lying flat on their
# largest face (z up). Dimensions and masses are plausible real values for the grocery items;
# the paper gives only "standard: 120-400 g" and the YCB cracker box (0.060 x 0.158 x 0.210 m).
# standard: both horizontal extents > 0.08 m (the Franka hand's opening), so ungraspable
#   top-down lying flat; thickness <= 0.07 m so graspable once pivoted; standing height after a
#   pivot >= 0.14 m, clear above the 0.10 m wall.
# short: both horizontal extents in (0.08, 0.10] m: ungraspable lying flat, graspable after a pivot,
#   but no taller than the 0.10 m wall when standing, whichever side faced the wall: they need a
#   pull away from the wall before the grasp (paper Table II).
# impossible: no extent the gripper can close across (all > 0.08 m); demonstration objects only.
cracker:   {box: [0.158, 0.210, 0.060], mass: 0.400, friction: 0.5, class: standard}
cereal:    {box: [0.190, 0.270, 0.070], mass: 0.370, friction: 0.5, class: standard}
cocoa:     {box: [0.145, 0.180, 0.065], mass: 0.250, friction: 0.5, class: standard}
flapjack:  {box: [0.150, 0.190, 0.045], mass: 0.300, friction: 0.5, class: standard}
oat:       {box: [0.160, 0.200, 0.055], mass: 0.350, friction: 0.5, class: standard}
seasoning: {box: [0.140, 0.175, 0.050], mass: 0.120, friction: 0.5, class: standard}
wafer:     {box: [0.150, 0.230, 0.050], mass: 0.200, friction: 0.5, class: standard}
camera:    {box: [0.090, 0.098, 0.055], mass: 0.180, friction: 0.5, class: short}
onion:     {box: [0.085, 0.096, 0.050], mass: 0.150, friction: 0.5, class: short}
meat:      {box: [0.092, 0.099, 0.060], mass: 0.340, friction: 0.5, class: short}
salt:      {box: [0.100, 0.135, 0.090], mass: 0.450, friction: 0.5, class: impossible}
coffee:    {box: [0.110, 0.160, 0.095], mass: 0.400, friction: 0.5, class: impossible}
chocolate: {box: [0.090, 0.200, 0.085], mass: 0.300, friction: 0.5, class: impossible}
