name: five_joints
description: a small layout
torso: torso
joints:
  - {name: torso}
  - {name: left_hand, parent: torso, side: left, mirror: right_hand}
  - {name: right_hand, parent: torso, side: right, mirror: left_hand}
  - {name: head, parent: torso}
  - {name: foot, parent: torso}
maps_to:
  three_joints:
    torso: [torso]
    hand: [right_hand, left_hand]
    foot: [foot]
