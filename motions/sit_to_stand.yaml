name: sit_to_stand
source: B-Human coderelease2019 mofs.sit + mofs.stand
stiffness: {head: 0.2, left_arm: 0.5, right_arm: 0.5, left_leg: 0.5, right_leg: 0.5}
keyframes:
- name: Sit_0
  duration: 1.0
  head: [0.0, 0.0]
  left_arm: [90.0, 10.1, -90.0, -8.2, -90.0, 0.0]
  right_arm: [90.0, -10.1, 90.0, 8.2, 90.0, 0.0]
  left_leg: [0.0, 0.0, -50.0, 121.04, -67.8, 0.0]
  right_leg: [null, 0.0, -50.0, 121.1, -67.8, 0.0]
  abort:
    pitch: [-35.0, 45.0]
    roll: [-30.0, 30.0]
- name: Stand_0
  duration: 2.0
  head: [0.0, 0.0]
  left_arm: [90.0, 7.0, 0.0, -2.5, -90.0, 0.0]
  right_arm: [90.0, -7.0, 0.0, 2.5, 90.0, 0.0]
  left_leg: [0.0, -0.0, -23.2, 52.5, -29.2, -0.0]
  right_leg: [null, 0.0, -23.2, 52.5, -29.2, 0.0]
  abort:
    pitch: [-25.0, 30.0]
    roll: [-25.0, 30.0]
  balance:
    phase: Stand
    com_goal_mm: [10.0, 0.0]
    pitch_joints: {LAnklePitch: 1.0, RAnklePitch: 1.0, LHipPitch: 0.5, RHipPitch: 0.5, LKneePitch: 0.7, RKneePitch: 0.7}
    roll_joints: {LAnkleRoll: 1.0, RAnkleRoll: 1.0}
