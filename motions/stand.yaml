name: stand
source: B-Human coderelease2019 mofs.stand
stiffness: {head: 0.4, left_arm: 0.75, right_arm: 0.75, left_leg: 0.75, right_leg: 0.75}
keyframes:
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
    setpoint_mm: [10.0, 0.0]
    pitch:
      p: 0.4
      p_boost_max: 0.0
      d: 0.3
      d_boost_max: 0.0
      positive: [30.0, 4.0, 1.0]
      negative: [-30.0, 2.0, 1.0]
      joints: {LAnklePitch: 1.0, RAnklePitch: 1.0, LHipPitch: 0.5, RHipPitch: 0.5, LKneePitch: 0.7, RKneePitch: 0.7}
    roll:
      p: 0.0
      p_boost_max: 0.0
      d: 0.0
      d_boost_max: 0.0
      positive: [50.0, 4.0, 1.0]
      negative: [-60.0, 2.0, 1.0]
      joints: {LAnkleRoll: 1.0, RAnkleRoll: 1.0}
