# Microsoft Kinect for Windows SDK v1 20-joint skeleton in the SDK's own order (NUI_SKELETON_POSITION_INDEX,
# 0-based), as UTKinect-Action3D stores it. The SDK names sides from the subject's point of view. The same
# joints as kinect_v1_20 (MSR Action3D's file order), in another order: the mapping below is by name.
name: kinect_sdk_20
description: Kinect for Windows SDK v1, 20 joints in NUI_SKELETON_POSITION_INDEX order (UTKinect-Action3D)
torso: spine
joints:
  - {name: hip_center}
  - {name: spine, parent: hip_center}
  - {name: shoulder_center, parent: spine}
  - {name: head, parent: shoulder_center}
  - {name: left_shoulder, parent: shoulder_center, side: left, mirror: right_shoulder}
  - {name: left_elbow, parent: left_shoulder, side: left, mirror: right_elbow}
  - {name: left_wrist, parent: left_elbow, side: left, mirror: right_wrist}
  - {name: left_hand, parent: left_wrist, side: left, mirror: right_hand}
  - {name: right_shoulder, parent: shoulder_center, side: right, mirror: left_shoulder}
  - {name: right_elbow, parent: right_shoulder, side: right, mirror: left_elbow}
  - {name: right_wrist, parent: right_elbow, side: right, mirror: left_wrist}
  - {name: right_hand, parent: right_wrist, side: right, mirror: left_hand}
  - {name: left_hip, parent: hip_center, side: left, mirror: right_hip}
  - {name: left_knee, parent: left_hip, side: left, mirror: right_knee}
  - {name: left_ankle, parent: left_knee, side: left, mirror: right_ankle}
  - {name: left_foot, parent: left_ankle, side: left, mirror: right_foot}
  - {name: right_hip, parent: hip_center, side: right, mirror: left_hip}
  - {name: right_knee, parent: right_hip, side: right, mirror: left_knee}
  - {name: right_ankle, parent: right_knee, side: right, mirror: left_ankle}
  - {name: right_foot, parent: right_ankle, side: right, mirror: left_foot}
maps_to:
  kinect_v1_20:
    left_shoulder: [left_shoulder]
    right_shoulder: [right_shoulder]
    shoulder_center: [shoulder_center]
    spine: [spine]
    left_hip: [left_hip]
    right_hip: [right_hip]
    hip_center: [hip_center]
    left_elbow: [left_elbow]
    right_elbow: [right_elbow]
    left_wrist: [left_wrist]
    right_wrist: [right_wrist]
    left_hand: [left_hand]
    right_hand: [right_hand]
    left_knee: [left_knee]
    right_knee: [right_knee]
    left_ankle: [left_ankle]
    right_ankle: [right_ankle]
    left_foot: [left_foot]
    right_foot: [right_foot]
    head: [head]
  openni15:
    head: [head]
    neck: [shoulder_center]
    torso: [spine]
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
