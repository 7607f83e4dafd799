# Microsoft Kinect v2 (Kinect for Windows SDK 2.0 JointType order, 0-based 0..24). The SDK names joints
# from the subject's side.
name: kinect_v2_25
description: Kinect v2 25 joints, SDK 2.0 JointType order
torso: spine_mid
joints:
  - {name: spine_base}
  - {name: spine_mid, parent: spine_base}
  - {name: neck, parent: spine_shoulder}
  - {name: head, parent: neck}
  - {name: left_shoulder, parent: spine_shoulder, side: left, mirror: right_shoulder}
  - {name: left_elbow, parent: left_shoulder, side: left, mirror: right_elbow}
  - {name: left_wrist, parent: left_elbow, side: left, mirror: right_wrist}
  - {name: left_hand, parent: left_wrist, side: left, mirror: right_hand}
  - {name: right_shoulder, parent: spine_shoulder, side: right, mirror: left_shoulder}
  - {name: right_elbow, parent: right_shoulder, side: right, mirror: left_elbow}
  - {name: right_wrist, parent: right_elbow, side: right, mirror: left_wrist}
  - {name: right_hand, parent: right_wrist, side: right, mirror: left_hand}
  - {name: left_hip, parent: spine_base, side: left, mirror: right_hip}
  - {name: left_knee, parent: left_hip, side: left, mirror: right_knee}
  - {name: left_ankle, parent: left_knee, side: left, mirror: right_ankle}
  - {name: left_foot, parent: left_ankle, side: left, mirror: right_foot}
  - {name: right_hip, parent: spine_base, side: right, mirror: left_hip}
  - {name: right_knee, parent: right_hip, side: right, mirror: left_knee}
  - {name: right_ankle, parent: right_knee, side: right, mirror: left_ankle}
  - {name: right_foot, parent: right_ankle, side: right, mirror: left_foot}
  - {name: spine_shoulder, parent: spine_mid}
  - {name: left_hand_tip, parent: left_hand, side: left, mirror: right_hand_tip}
  - {name: left_thumb, parent: left_hand, side: left, mirror: right_thumb}
  - {name: right_hand_tip, parent: right_hand, side: right, mirror: left_hand_tip}
  - {name: right_thumb, parent: right_hand, side: right, mirror: left_thumb}
maps_to:
  openni15:
    head: [head]
    neck: [neck]
    torso: [spine_mid]
    right_shoulder: [right_shoulder]
    right_elbow: [right_elbow]
    right_hand: [right_hand]
    left_shoulder: [left_shoulder]
    left_elbow: [left_elbow]
    left_hand: [left_hand]
    right_hip: [right_hip]
    right_knee: [right_knee]
    right_foot: [right_ankle]
    left_hip: [left_hip]
    left_knee: [left_knee]
    left_foot: [left_ankle]
