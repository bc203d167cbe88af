model: fr3
fci_host: 127.0.0.1
realtime: ignore
relative_dynamics_factor: 0.15
pose_source: {kind: zmq, address: 'tcp://127.0.0.1:41865', object: cocoa, max_age: 0.5333333333333333}
safety:
  workspace:
    min: [0.15, -0.6, 0.0]
    max: [0.9, 0.6, 0.6]
  joint_margin: 0.05
  max_tcp_speed: 0.25
collision:
  torque_thresholds: [20.0, 20.0, 18.0, 18.0, 16.0, 14.0, 12.0]
  force_thresholds: [20.0, 20.0, 20.0, 25.0, 25.0, 25.0]
