name: arm_stretched_back
description: >-
  Supine with the left arm stretched out above the head (after a dive; mirrored for the right
  arm): stretch the opposite leg and tip a little towards it, which frees the stretched arm from
  the floor, then bring the arm from above the head to beside the body; the back get-up follows.
source: Written for this project after the thesis's ArmStretched motion (MISSION 3.2), tuned in simulation.
next: back
stiffness: {head: 0.3, left_arm: 0.8, right_arm: 0.6, left_leg: 0.7, right_leg: 0.7}
abort: {pitch: [-150.0, 10.0], roll: [-70.0, 70.0]}
keyframes:
- name: tip_free
  duration: 0.35
  head: [0.0, 20.0]
  left_arm: [-60.0, 30.0, 0.0, -5.0, -90.0, 0.0]
  right_arm: [90.0, -20.0, 0.0, 5.0, 90.0, 0.0]
  left_leg: [0.0, 15.0, 0.0, 0.0, 0.0, 0.0]
  right_leg: [null, -30.0, -20.0, 0.0, 0.0, 0.0]
- name: arm_up
  duration: 0.3
  left_arm: [20.0, 30.0, 0.0, -5.0, -90.0, 0.0]
- name: arm_beside
  duration: 0.3
  left_arm: [90.0, 15.0, 0.0, -5.0, -90.0, 0.0]
  left_leg: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  right_leg: [null, 0.0, 0.0, 0.0, 0.0, 0.0]
