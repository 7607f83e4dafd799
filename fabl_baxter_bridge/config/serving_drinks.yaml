# The paper's serving-drinks task (Han et al., ICRA 2017): six robot actions, each started by a gesture of
# the person in front of Baxter, in this order. Gestures are the labels of the Baxter-data model (right/
# left arm up, right/left pour, right/left serve, right/left arm down); "left pour" and "right serve" start
# nothing here, so they count as wrong triggers. Angles in radians, [s0, s1, e0, e1, w0, w1, w2]; every pose
# is checked against Baxter's joint limits when the file is loaded.
name: serving_drinks
description: fetch bottle (right), fetch cup (left), pour, put the bottle back, serve the cup, put the cup back
settings:
  hold_decisions: 5        # consecutive decisions of the trigger label (hold_seconds > 0 uses time instead)
  hold_seconds: 0.0
  min_score: 0.3           # decisions below this break a hold
  stale_seconds: 1.0       # no behaviour message for this long pauses the task
  command_rate_hz: 100.0   # position commands while an arm moves
  speed_fraction: 0.3      # of Baxter's maximum joint speeds
  rest_labels: [idle]      # labels that mean no gesture: like none, they break holds and are no wrong trigger
home:
  left:  [0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0]
  right: [0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0]
actions:
  fetch_bottle:
    arm: right
    gripper: grip
    waypoints:
      - {name: above_bottle, positions: [-0.60, -0.40, 0.10, 1.30, -0.10, 0.70, 0.00]}
      - {name: at_bottle,    positions: [-0.60, -0.20, 0.10, 1.45, -0.10, 0.40, 0.00]}
  fetch_cup:
    arm: left
    gripper: grip
    waypoints:
      - {name: above_cup, positions: [0.60, -0.40, -0.10, 1.30, 0.10, 0.70, 0.00]}
      - {name: at_cup,    positions: [0.60, -0.20, -0.10, 1.45, 0.10, 0.40, 0.00]}
  pour:
    arm: right
    waypoints:
      - {name: over_cup, positions: [-0.20, -0.50, 0.10, 1.20, -0.10, 0.80, 0.00]}
      - {name: tilted,   positions: [-0.20, -0.50, 0.10, 1.20, -0.10, 0.80, 1.50]}
      - {name: upright,  positions: [-0.20, -0.50, 0.10, 1.20, -0.10, 0.80, 0.00]}
  put_bottle_back:
    arm: right
    gripper: release
    waypoints:
      - {name: at_bottle_place, positions: [-0.60, -0.20, 0.10, 1.45, -0.10, 0.40, 0.00]}
  serve_cup:
    arm: left
    waypoints:
      - {name: to_person, positions: [0.20, -0.30, -0.10, 0.90, 0.10, 0.60, 0.00]}
  put_cup_back:
    arm: left
    gripper: release
    waypoints:
      - {name: at_cup_place, positions: [0.60, -0.20, -0.10, 1.45, 0.10, 0.40, 0.00]}
steps:
  - {action: fetch_bottle,    trigger: right arm up}
  - {action: fetch_cup,       trigger: left arm up}
  - {action: pour,            trigger: right pour}
  - {action: put_bottle_back, trigger: right arm down}
  - {action: serve_cup,       trigger: left serve}
  - {action: put_cup_back,    trigger: left arm down}
