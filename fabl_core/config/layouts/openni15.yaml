# OpenNI / NiTE 15-joint skeleton, in the tracker's output order (the FABL Baxter data use it).
# Sides are the *subject's*: OpenNI mirrors the image, so its "left" joints 4-6 are the subject's right
# arm (they move in "right arm up"). Joint numbers in the data files are 1-based in this order.
name: openni15
description: OpenNI/NiTE 15 joints; FABL Baxter data (joints 4-6 and 10-12 are the subject's right side)
torso: torso
joints:
  - {name: head, parent: neck}
  - {name: neck, parent: torso}
  - {name: torso}
  - {name: right_shoulder, parent: neck, side: right, mirror: left_shoulder}
  - {name: right_elbow, parent: right_shoulder, side: right, mirror: left_elbow}
  - {name: right_hand, parent: right_elbow, side: right, mirror: left_hand}
  - {name: left_shoulder, parent: neck, side: left, mirror: right_shoulder}
  - {name: left_elbow, parent: left_shoulder, side: left, mirror: right_elbow}
  - {name: left_hand, parent: left_elbow, side: left, mirror: right_hand}
  - {name: right_hip, parent: torso, side: right, mirror: left_hip}
  - {name: right_knee, parent: right_hip, side: right, mirror: left_knee}
  - {name: right_foot, parent: right_knee, side: right, mirror: left_foot}
  - {name: left_hip, parent: torso, side: left, mirror: right_hip}
  - {name: left_knee, parent: left_hip, side: left, mirror: right_knee}
  - {name: left_foot, parent: left_knee, side: left, mirror: right_foot}
