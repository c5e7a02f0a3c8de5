name: from_split
source: B-Human coderelease2019 getUpEngine.cfg mofs.fromSplit
stiffness: {head: 0.3, left_arm: 0.4, right_arm: 0.4, left_leg: 1.0, right_leg: 1.0}
keyframes:
# FromSplit can start with the trunk still leaning back (downhill, a weak sit-up: the back
# motion's ArmPush ran out of time). Rising at the usual pace then adds backward momentum and
# the robot tips back; rising in twice the time keeps the centre of mass over the feet.
- if: {var: torso_pitch, max: -12.0}
  then:
  - &halfsplitt_0
    name: HalfSplitt_0
    duration: 0.8
    head: [0.0, 29.5]
    left_arm: [115.8, -7.6, -84.6, -15.9, -90.0, 0.0]
    right_arm: [119.5, -39.7, 99.4, 8.2, 90.0, 0.0]
    left_leg: [-65.5, 11.6, -35.0, 121.04, -30.1, -10.0]
    right_leg: [null, -30.0, -88.0, 48.7, 52.8, 0.0]
    abort:
      pitch: [-30.0, 50.0]
      roll: [-70.0, 70.0]
    balance:
      setpoint_mm: [-20.0, 3.5]
      pitch:
        p: 2.0
        p_boost_max: 5.0
        d: 0.5
        d_boost_max: 0.0
        positive: [30.0, 4.0, 5.0]
        negative: [-50.0, 4.0, 1.0]
        joints: {LAnklePitch: 1.0}
      roll:
        p: 1.0
        p_boost_max: 0.0
        d: 0.5
        d_boost_max: 0.5
        positive: [30.0, 2.0, 1.0]
        negative: [-30.0, 2.0, 1.0]
        joints: {}
  else:
  - <<: *halfsplitt_0
    duration: 0.4
- name: HalfSplitt_1
  duration: 0.017
  head: [0.0, 29.5]
  left_arm: [115.8, -7.6, -84.6, -15.9, -90.0, 0.0]
  right_arm: [119.5, -39.7, 99.4, 8.2, 90.0, 0.0]
  left_leg: [-65.5, 11.6, -35.0, 121.04, -30.1, -10.0]
  right_leg: [null, -30.0, -88.0, 54.7, 52.8, 0.0]
  abort:
    pitch: [-30.0, 50.0]
    roll: [-70.0, 70.0]
  balance:
    setpoint_mm: [-20.0, 3.5]
    pitch:
      p: 2.0
      p_boost_max: 5.0
      d: 0.5
      d_boost_max: 0.0
      positive: [30.0, 4.0, 5.0]
      negative: [-50.0, 4.0, 1.0]
      joints: {LAnklePitch: 1.0}
    roll:
      p: 1.0
      p_boost_max: 0.0
      d: 0.5
      d_boost_max: 0.5
      positive: [30.0, 2.0, 1.0]
      negative: [-30.0, 2.0, 1.0]
      joints: {}
- name: Splitt_2
  duration: 0.3
  head: [0.0, 0.0]
  left_arm: [90.0, 30.0, -50.0, -2.0, -90.0, 0.0]
  right_arm: [90.0, -30.0, 50.0, 2.0, 90.0, 0.0]
  left_leg: [-40.0, 6.5, -60.0, 121.04, -33.0, -14.0]
  right_leg: [null, -30.0, -87.0, 121.47, -17.0, 22.0]
  abort:
    pitch: [-40.0, 40.0]
    roll: [-70.0, 70.0]
  compensation:
  - joint: LHipYawPitch
    min: 0.0
    max: 15.0
    targets: {LHipPitch: 0.53, LAnkleRoll: 0.53, RAnklePitch: 0.467, RAnkleRoll: -0.53}
  - joint: RKneePitch
    min: 35.0
    max: 36.0
    targets: {RAnklePitch: 0.5}
  balance:
    setpoint_mm: [-10.0, 0.0]
    pitch:
      p: 4.0
      p_boost_max: 5.0
      d: 1.0
      d_boost_max: 1.0
      positive: [20.0, 2.0, 3.0]
      negative: [-50.0, 2.0, 1.0]
      joints: {LAnklePitch: 1.0, RAnklePitch: -0.5}
    roll:
      p: 1.0
      p_boost_max: 0.0
      d: 1.0
      d_boost_max: 0.0
      positive: [60.0, 2.0, 1.0]
      negative: [-20.0, 2.0, 1.0]
      joints: {}
- name: Splitt_3
  duration: 0.1
  head: [0.0, 0.0]
  left_arm: [90.0, 30.0, -50.0, -2.0, -90.0, 0.0]
  right_arm: [90.0, -30.0, 50.0, 2.0, 90.0, 0.0]
  left_leg: [-40.0, 6.5, -60.0, 121.04, -33.0, -10.0]
  right_leg: [null, -15.0, -87.0, 121.47, -17.0, 10.0]
  abort:
    pitch: [-40.0, 40.0]
    roll: [-70.0, 70.0]
  compensation:
  - joint: LHipYawPitch
    min: 0.0
    max: 15.0
    targets: {LHipPitch: 0.53, LAnkleRoll: 0.53, RAnklePitch: 0.467, RAnkleRoll: -0.53}
  balance:
    setpoint_mm: [-10.0, 0.0]
    pitch:
      p: 4.0
      p_boost_max: 5.0
      d: 1.0
      d_boost_max: 1.0
      positive: [20.0, 2.0, 3.0]
      negative: [-50.0, 2.0, 1.0]
      joints: {LAnklePitch: 1.0, RAnklePitch: 1.0}
    roll:
      p: 1.0
      p_boost_max: 0.0
      d: 1.0
      d_boost_max: 0.0
      positive: [60.0, 2.0, 1.0]
      negative: [-20.0, 2.0, 1.0]
      joints: {}
  # The right leg is pulled under the body while the weight is on the left leg. A hot knee
  # (derated above 70 C) pulls slowly: wait until it is under (110 deg) before Splitt_4 loads it,
  # or the robot squats with that foot in front and tips back (the thesis's soft knees).
  wait:
    until: {var: joint_angle, joint: RKneePitch, min: 110.0}
    max: 0.6
    cancel: 8
- name: Splitt_4
  duration: 0.3
  head: [0.0, 0.0]
  left_arm: [90.0, 30.0, -50.0, -2.0, -90.0, 0.0]
  right_arm: [90.0, -30.0, 50.0, 2.0, 90.0, 0.0]
  left_leg: [-40.0, 0.0, -60.0, 121.04, -41.0, 0.0]
  right_leg: [null, 0.0, -60.0, 121.47, -41.0, 0.0]
  abort:
    pitch: [-40.0, 40.0]
    roll: [-70.0, 70.0]
  compensation:
  - joint: LHipYawPitch
    min: 0.0
    max: 15.0
    targets: {LHipRoll: -0.333, LHipPitch: 0.533, LAnklePitch: 0.4, LAnkleRoll: 0.4, RHipRoll: 0.333, RAnklePitch: 0.67, RAnkleRoll: -0.6}
  - joint: RHipPitch
    min: 4.0
    max: 8.0
    targets: {RAnklePitch: 0.52}
  balance:
    setpoint_mm: [0.0, 0.0]
    pitch:
      p: 4.0
      p_boost_max: 5.0
      d: 1.0
      d_boost_max: 1.0
      positive: [20.0, 2.0, 3.0]
      negative: [-50.0, 2.0, 1.0]
      joints: {LAnklePitch: 1.0, RAnklePitch: 1.0, LHipPitch: 1.0, RHipPitch: 1.0}
    roll:
      p: 1.0
      p_boost_max: 0.0
      d: 1.0
      d_boost_max: 0.0
      positive: [60.0, 2.0, 1.0]
      negative: [-20.0, 2.0, 1.0]
      joints: {}
- name: ReduceVel_5
  duration: 0.3
  head: [0.0, 0.0]
  left_arm: [90.0, 15.0, -30.0, -2.5, -90.0, 0.0]
  right_arm: [90.0, -15.0, 30.0, 2.5, 90.0, 0.0]
  left_leg: [0.0, -5.0, -53.0, 121.04, -67.8, 0.0]
  right_leg: [null, 5.0, -53.0, 121.47, -67.8, 0.0]
  abort:
    pitch: [-60.0, 45.0]
    roll: [-50.0, 50.0]
  compensation:
  - joint: LHipYawPitch
    min: 0.0
    max: 25.0
    targets: {LHipPitch: 0.867, RHipPitch: 0.867}
  - joint: RHipPitch
    min: 5.0
    max: 8.0
    targets: {RAnklePitch: 0.4}
  balance:
    setpoint_mm: [10.0, 0.0]
    pitch:
      p: 1.0
      p_boost_max: 1.0
      d: 2.0
      d_boost_max: 0.0
      positive: [15.0, 2.0, 1.0]
      negative: [-15.0, 2.0, 1.0]
      joints: {LAnklePitch: 1.0, RAnklePitch: 1.0, LHipPitch: 0.5, RHipPitch: 0.5}
    roll:
      p: 0.0
      p_boost_max: 0.0
      d: 0.0
      d_boost_max: 0.0
      positive: [60.0, 2.0, 1.0]
      negative: [-50.0, 2.0, 1.0]
      joints: {}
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
