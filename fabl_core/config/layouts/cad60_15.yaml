# Cornell CAD-60 (Kinect v1 via OpenNI/PrimeSense NITE), 15 joints in the order of the data files.
# The files name joints from the subject's side ("left shoulder" is the subject's left).
name: cad60_15
description: CAD-60 15 joints (head, neck, torso, shoulders, elbows, hips, knees, hands, feet)
torso: torso
joints:
  - {name: head, parent: neck}
  - {name: neck, parent: torso}
  - {name: torso}
  - {name: left_shoulder, parent: neck, side: left, mirror: right_shoulder}
  - {name: left_elbow, parent: left_shoulder, side: left, mirror: right_elbow}
  - {name: right_shoulder, parent: neck, side: right, mirror: left_shoulder}
  - {name: right_elbow, parent: right_shoulder, side: right, mirror: left_elbow}
  - {name: left_hip, parent: torso, side: left, mirror: right_hip}
  - {name: left_knee, parent: left_hip, side: left, mirror: right_knee}
  - {name: right_hip, parent: torso, side: right, mirror: left_hip}
  - {name: right_knee, parent: right_hip, side: right, mirror: left_knee}
  - {name: left_hand, parent: left_elbow, side: left, mirror: right_hand}
  - {name: right_hand, parent: right_elbow, side: right, mirror: left_hand}
  - {name: left_foot, parent: left_knee, side: left, mirror: right_foot}
  - {name: right_foot, parent: right_knee, side: right, mirror: left_foot}
maps_to:
  openni15:
    head: [head]
    neck: [neck]
    torso: [torso]
    right_shoulder: [right_shoulder]
    right_elbow: [right_elbow]
    right_hand: [right_hand]
    left_shoulder: [left_shoulder]
    left_elbow: [left_elbow]
    left_hand: [left_hand]
    right_hip: [right_hip]
    right_knee: [right_knee]
    right_foot: [right_foot]
    left_hip: [left_hip]
    left_knee: [left_knee]
    left_foot: [left_foot]
