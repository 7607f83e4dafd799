# Azure Kinect Body Tracking SDK (k4abt_joint_id_t order, 0-based 0..31). Joints are named from the
# subject's side.
name: azure_kinect_32
description: Azure Kinect body tracking, 32 joints
torso: spine_navel
joints:
  - {name: pelvis}
  - {name: spine_navel, parent: pelvis}
  - {name: spine_chest, parent: spine_navel}
  - {name: neck, parent: spine_chest}
  - {name: left_clavicle, parent: spine_chest, side: left, mirror: right_clavicle}
  - {name: left_shoulder, parent: left_clavicle, side: left, mirror: right_shoulder}
  - {name: left_elbow, parent: left_shoulder, side: left, mirror: right_elbow}
  - {name: left_wrist, parent: left_elbow, side: left, mirror: right_wrist}
  - {name: left_hand, parent: left_wrist, side: left, mirror: right_hand}
  - {name: left_hand_tip, parent: left_hand, side: left, mirror: right_hand_tip}
  - {name: left_thumb, parent: left_wrist, side: left, mirror: right_thumb}
  - {name: right_clavicle, parent: spine_chest, side: right, mirror: left_clavicle}
  - {name: right_shoulder, parent: right_clavicle, side: right, mirror: left_shoulder}
  - {name: right_elbow, parent: right_shoulder, side: right, mirror: left_elbow}
  - {name: right_wrist, parent: right_elbow, side: right, mirror: left_wrist}
  - {name: right_hand, parent: right_wrist, side: right, mirror: left_hand}
  - {name: right_hand_tip, parent: right_hand, side: right, mirror: left_hand_tip}
  - {name: right_thumb, parent: right_wrist, side: right, mirror: left_thumb}
  - {name: left_hip, parent: pelvis, side: left, mirror: right_hip}
  - {name: left_knee, parent: left_hip, side: left, mirror: right_knee}
  - {name: left_ankle, parent: left_knee, side: left, mirror: right_ankle}
  - {name: left_foot, parent: left_ankle, side: left, mirror: right_foot}
  - {name: right_hip, parent: pelvis, side: right, mirror: left_hip}
  - {name: right_knee, parent: right_hip, side: right, mirror: left_knee}
  - {name: right_ankle, parent: right_knee, side: right, mirror: left_ankle}
  - {name: right_foot, parent: right_ankle, side: right, mirror: left_foot}
  - {name: head, parent: neck}
  - {name: nose, parent: head}
  - {name: left_eye, parent: head, side: left, mirror: right_eye}
  - {name: left_ear, parent: head, side: left, mirror: right_ear}
  - {name: right_eye, parent: head, side: right, mirror: left_eye}
  - {name: right_ear, parent: head, side: right, mirror: left_ear}
maps_to:
  openni15:
    head: [head]
    neck: [neck]
    torso: [spine_navel, spine_chest]   # OpenNI's torso lies between the two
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
