# Microsoft Kinect v1 20-joint skeleton in the order of the MSR Action3D files (1-based there).
# Sides are the subject's: in "high arm wave" (a01) the even-numbered arm joints move, and that
# action is performed with the right arm, so even = right. The torso of the FABL features is the spine.
name: kinect_v1_20
description: Kinect v1 20 joints, MSR Action3D order (even-numbered limb joints are the subject's right)
torso: spine
joints:
  - {name: left_shoulder, parent: shoulder_center, side: left, mirror: right_shoulder}
  - {name: right_shoulder, parent: shoulder_center, side: right, mirror: left_shoulder}
  - {name: shoulder_center, parent: spine}
  - {name: spine, parent: hip_center}
  - {name: left_hip, parent: hip_center, side: left, mirror: right_hip}
  - {name: right_hip, parent: hip_center, side: right, mirror: left_hip}
  - {name: hip_center}
  - {name: left_elbow, parent: left_shoulder, side: left, mirror: right_elbow}
  - {name: right_elbow, parent: right_shoulder, side: right, mirror: left_elbow}
  - {name: left_wrist, parent: left_elbow, side: left, mirror: right_wrist}
  - {name: right_wrist, parent: right_elbow, side: right, mirror: left_wrist}
  - {name: left_hand, parent: left_wrist, side: left, mirror: right_hand}
  - {name: right_hand, parent: right_wrist, side: right, mirror: left_hand}
  - {name: left_knee, parent: left_hip, side: left, mirror: right_knee}
  - {name: right_knee, parent: right_hip, side: right, mirror: left_knee}
  - {name: left_ankle, parent: left_knee, side: left, mirror: right_ankle}
  - {name: right_ankle, parent: right_knee, side: right, mirror: left_ankle}
  - {name: left_foot, parent: left_ankle, side: left, mirror: right_foot}
  - {name: right_foot, parent: right_ankle, side: right, mirror: left_foot}
  - {name: head, parent: shoulder_center}
# Down-sampling onto the 15 OpenNI body parts (the paper's claim: a model trained on one device runs on
# another): each OpenNI joint is the mean of the listed joints.
maps_to:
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
