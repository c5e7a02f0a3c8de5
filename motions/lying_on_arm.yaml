name: lying_on_arm
source: B-Human coderelease2019 mofs.recoverArmLeftFrontLyingOn
next: front_fast
mirror: none
stiffness: {head: 0.0, left_arm: 0.4, right_arm: 0.4, left_leg: 0.7, right_leg: 0.7}
keyframes:
- name: ErrorPhase_0
  duration: 0.8
  head: [0.0, 0.0]
  left_arm: [63.5, 21.6, 0.0, -82.5, -27.6, 0.0]
  right_arm: [63.5, -21.6, 0.0, 82.5, 27.6, 0.0]
  left_leg: [-30.0, -10.0, -14.0, 3.4, -66.0, 0.0]
  right_leg: [null, 10.0, -14.0, 3.4, -66.0, 0.0]
  abort:
    pitch: [-180.0, 180.0]
    roll: [-90.0, 90.0]
- name: ErrorPhase_1
  duration: 0.5
  head: [0.0, 0.0]
  left_arm: [90.0, 10.1, -90.0, -8.2, -90.0, 0.0]
  right_arm: [90.0, -10.1, 90.0, 8.2, 90.0, 0.0]
  left_leg: [-29.0, -13.0, -51.0, -1.7, -32.0, 5.0]
  right_leg: [null, 13.0, -51.0, -1.7, -32.0, -5.0]
  abort:
    pitch: [-180.0, 180.0]
    roll: [-90.0, 90.0]
- name: ErrorPhase_2
  duration: 0.8
  head: [null, null]
  left_arm: [90.0, 76.0, 0.0, -2.0, -90.0, 0.0]
  right_arm: [90.0, -76.0, 0.0, 2.0, 90.0, 0.0]
  left_leg: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  right_leg: [null, 0.0, 0.0, 0.0, 0.0, 0.0]
  abort:
    pitch: [-180.0, 180.0]
    roll: [-90.0, 90.0]
