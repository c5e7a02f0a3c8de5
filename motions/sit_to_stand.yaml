name: sit_to_stand
description: 'Squatting on the feet (B-Human''s sit pose) to standing: the common sit-to-stand that ends every get-up (MISSION 3.2, 0.7 s), a
  sit keyframe that waits until the pitch rate settles, then stand.'
source: B-Human coderelease2019 mofs.fromSplit lines 6-7 (the same keyframes end motions/from_split.yaml)
stiffness: {head: 0.3, left_arm: 0.4, right_arm: 0.4, left_leg: 1.0, right_leg: 1.0}
abort:
  pitch: [-35.0, 45.0]
  roll: [-30.0, 30.0]
keyframes:
- name: Sit_6
  duration: 0.2
  head: [0.0, 0.0]
  left_arm: [90.0, 7.0, -20.0, -2.5, -90.0, 0.0]
  right_arm: [90.0, -7.0, 20.0, 2.5, 90.0, 0.0]
  left_leg: [0.0, -5.0, -53.0, 121.0, -67.8, 0.0]
  right_leg: [null, 5.0, -53.0, 121.0, -67.8, 0.0]
  abort:
    pitch: [-35.0, 45.0]
    roll: [-30.0, 30.0]
  wait:
    until: {var: pitch_rate, min: -16.67, max: 16.67}
    max: 1.0
    cancel: 8
  compensation:
  - joint: LHipYawPitch
    min: 0.0
    max: 25.0
    targets: {LHipPitch: 0.867, RHipPitch: 0.867}
  balance:
    setpoint_mm: [10.0, 0.0]
    pitch:
      p: 0.0
      p_boost_max: 0.0
      d: 1.0
      d_boost_max: 1.0
      positive: [30.0, 2.0, 1.0]
      negative: [-15.0, 2.0, 1.0]
      joints: {LAnklePitch: 1.0, RAnklePitch: 1.0, LHipPitch: 0.5, RHipPitch: 0.5, LKneePitch: 0.8, RKneePitch: 0.8}
    roll:
      p: 0.0
      p_boost_max: 0.0
      d: 1.0
      d_boost_max: 0.0
      positive: [60.0, 2.0, 1.0]
      negative: [-50.0, 2.0, 1.0]
      joints: {LAnkleRoll: 1.0, RAnkleRoll: 1.0}
- name: Stand_7
  duration: 0.5
  head: [0.0, 0.0]
  left_arm: [90.0, 7.0, 0.0, -2.5, -90.0, 0.0]
  right_arm: [90.0, -7.0, 0.0, 2.5, 90.0, 0.0]
  left_leg: [0.0, 0.0, -21.3, 48.9, -27.6, 0.0]
  right_leg: [null, 0.0, -21.2, 49.0, -27.6, 0.0]
  abort:
    pitch: [-25.0, 30.0]
    roll: [-25.0, 30.0]
  compensation:
  - joint: LHipYawPitch
    min: 15.0
    max: 30.0
    targets: {LHipPitch: 0.3, RHipPitch: 0.3}
  balance:
    setpoint_mm: [10.0, 0.0]
    pitch:
      p: 0.4
      p_boost_max: 0.0
      d: 0.3
      d_boost_max: 0.0
      positive: [30.0, 4.0, 1.0]
      negative: [-30.0, 2.0, 1.0]
      joints: {LAnklePitch: 1.0, RAnklePitch: 1.0, LHipPitch: 0.5, RHipPitch: 0.5, LKneePitch: 0.8, RKneePitch: 0.8}
    roll:
      p: 0.0
      p_boost_max: 0.0
      d: 0.0
      d_boost_max: 0.0
      positive: [50.0, 4.0, 1.0]
      negative: [-60.0, 2.0, 1.0]
      joints: {LAnkleRoll: 1.0, RAnkleRoll: 1.0}
