name: side_roll
source: B-Human coderelease2019 mofs.recoverFromSideBack
stiffness: {head: 0.0, left_arm: 0.3, right_arm: 0.2, left_leg: 0.3, right_leg: 0.3}
keyframes:
- name: ErrorPhase_0
  duration: 1.0
  head: [0.0, 0.0]
  left_arm: [90.0, 76.0, 0.0, -2.0, -90.0, 0.0]
  right_arm: [90.0, -76.0, -0.0, 2.0, 90.0, 0.0]
  left_leg: [0.0, -0.0, 27.73, 0.0, 0.0, -0.0]
  right_leg: [null, 0.0, 0.0, 0.0, 0.0, 0.0]
  abort:
    pitch: [-180.0, 180.0]
    roll: [-90.0, 90.0]
