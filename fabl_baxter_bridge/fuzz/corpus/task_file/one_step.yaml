name: one_step
settings: {hold_decisions: 2, stale_seconds: 1.0, command_rate_hz: 50.0, speed_fraction: 0.5, rest_labels: [idle]}
home:
  left:  [0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0]
  right: [0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0]
actions:
  wave:
    arm: right
    gripper: grip
    waypoints:
      - {name: up, positions: [-0.6, -0.4, 0.1, 1.3, -0.1, 0.7, 0.0]}
steps:
  - {action: wave, trigger: right arm up}
