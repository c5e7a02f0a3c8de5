name: arm_stretched
description: >-
  Prone with the left arm stretched out above the head (after a dive; mirrored for the right arm),
  the thesis's ArmStretched (2.4 s): stretch the opposite leg out and tip towards it, which lifts the
  stretched arm's shoulder off the floor, sweep the arm out to the side and back beside the body,
  then lie flat again; the front get-up follows.
source: Written for this project after the thesis's ArmStretched (MISSION 3.2), tuned in simulation on the lab robots.
next: front_fast
stiffness: {head: 0.3, left_arm: 0.8, right_arm: 0.7, left_leg: 0.7, right_leg: 0.7}
abort: {pitch: [20.0, 160.0], roll: [-70.0, 70.0]}
keyframes:
- name: tip_free
  duration: 0.6
  head: [0.0, -20.0]
  left_arm: [-100.0, 60.0, 0.0, -5.0, -90.0, 0.0]
  right_arm: [60.0, -40.0, 0.0, 60.0, 90.0, 0.0]
  left_leg: [0.0, 20.0, -40.0, 60.0, 0.0, 0.0]
  right_leg: [null, -40.0, 0.0, 0.0, 0.0, 0.0]
- name: arm_out
  duration: 0.6
  left_arm: [-30.0, 76.0, 0.0, -5.0, -90.0, 0.0]
- name: arm_back
  duration: 0.6
  left_arm: [90.0, 60.0, 0.0, -5.0, -90.0, 0.0]
- name: lie_flat
  duration: 0.6
  head: [0.0, 0.0]
  left_arm: [90.0, 10.0, 0.0, -5.0, -90.0, 0.0]
  right_arm: [90.0, -10.0, 0.0, 5.0, 90.0, 0.0]
  left_leg: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  right_leg: [null, 0.0, 0.0, 0.0, 0.0, 0.0]
