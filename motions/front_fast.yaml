name: front_fast
source: B-Human coderelease2019 getUpEngine.cfg mofs.recoverFast + mofs.front
mirror: alternate
stiffness: {head: 0.2, left_arm: 0.5, right_arm: 0.5, left_leg: 1.0, right_leg: 1.0}
abort:
  pitch: &id001 [-10.0, 180.0]
  roll: [-90.0, 90.0]
keyframes:
- name: recover
  duration: 0.4
  head: [0.0, 0.0]
  left_arm: [90.0, 76.0, 0.0, -2.0, -90.0, 0.0]
  right_arm: [90.0, -76.0, 0.0, 2.0, 90.0, 0.0]
  left_leg: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  right_leg: [null, 0.0, 0.0, 0.0, 0.0, 0.0]
  abort:
    pitch: *id001
    roll: [-90.0, 90.0]
- name: ErrorPhase_0
  duration: 0.3
  head: [-0.0, -30.0]
  left_arm: [68.5, 71.9, -119.5, -4.6, -90.0, 0.0]
  right_arm: [84.6, -72.9, 119.5, 6.4, 90.0, 0.0]
  left_leg: [0.0, 0.0, -21.3, 48.9, -27.6, 0.0]
  right_leg: [null, 0.0, -21.2, 49.0, -27.6, 0.0]
  abort:
    pitch: [-10.0, 180.0]
    roll: [-90.0, 90.0]
- name: ErrorPhase_1
  duration: 0.2
  head: [0.0, -30.0]
  left_arm: [-13.9, 68.2, -119.5, -11.1, -90.0, 0.0]
  right_arm: [-13.5, -67.9, 119.5, 8.0, 90.0, 0.0]
  left_leg: [-3.9, -0.2, -84.6, 121.04, -52.9, 2.3]
  right_leg: [null, -0.7, -80.2, 121.47, -47.9, 2.2]
  abort:
    pitch: [-10.0, 180.0]
    roll: [-90.0, 90.0]
- &error_phase_2
  name: ErrorPhase_2
  duration: 0.2
  head: [0.0, -30.0]
  left_arm: [-13.9, 68.2, -119.5, -65.0, -90.0, 0.0]
  right_arm: [-13.5, -67.9, 119.5, 65.0, 90.0, 0.0]
  left_leg: [0.3, -1.6, -57.6, 41.7, -68.0, 4.5]
  right_leg: [null, -0.6, -57.2, 42.7, -67.97, 0.3]
  abort:
    pitch: [-10.0, 180.0]
    roll: [-90.0, 90.0]
- &arm_pushing_3
  name: ArmPushing_3
  # 0.35 s (B-Human: 0.25): the arms swing up under the body here; at the arms' identified
  # torque a faster swing leaves them no torque on the motor's speed line (docs/methods.md)
  duration: 0.35
  head: [0.0, -30.0]
  left_arm: [-39.64, -3.87, -90.62, -88.07, -87.54, 0.0]
  right_arm: [-39.39, 16.61, 103.36, 80.51, 84.37, 0.0]
  left_leg: [-28.4, -17.52, -88.0, -5.29, -10.54, -20.8]
  right_leg: [null, 17.52, -88.0, -5.9, -10.54, 20.8]
  abort:
    pitch: [-10.0, 160.0]
    roll: [-90.0, 90.0]
  compensation:
  - joint: LHipYawPitch
    min: -1.0
    max: -15.0
    targets: {LHipPitch: 1.0, RHipPitch: 1.0}
- &arm_pushing_4
  name: ArmPushing_4
  duration: 0.25
  head: [-0.0, -30.0]
  left_arm: [0.0, 0.7, -119.5, -2.0, -89.12, 0.0]
  right_arm: [0.0, 5.36, 117.33, 2.0, 87.19, 0.0]
  left_leg: [-54.24, -19.8, -87.05, 97.72, -23.53, 5.0]
  right_leg: [null, 19.37, -88.0, 82.78, 8.0, 6.92]
  stiffness: &stiff_arms {LShoulderPitch: 1.0, LShoulderRoll: 1.0, LElbowYaw: 1.0, LElbowRoll: 1.0, RShoulderPitch: 1.0, RShoulderRoll: 1.0,
    RElbowYaw: 1.0, RElbowRoll: 1.0}
  abort:
    pitch: [-10.0, 160.0]
    roll: [-90.0, 90.0]
  wait:
    until: {var: torso_pitch, max: 70.0}
    max: 0.41
    cancel: null
  compensation:
  - joint: LHipYawPitch
    min: -1.0
    max: -15.0
    targets: {LHipPitch: 1.0, RHipPitch: 1.0}
# Reswing (2026-12-22, not B-Human's): a robot whose swing left it in a pike on its head, torso
# still pitched 103 deg or more when ArmPushing_4's wait ran out, hangs on all fours after
# PullFeetUnder and falls onto its face in PushingWithArmsFromGround_5 (dr seeds 7000-7399: 4 of 4;
# every robot that stood was at 99 deg or less). It lies down into ErrorPhase_2's pose and swings
# again (docs/methods.md)
- if: {var: torso_pitch, min: 103.0}
  then:  # the three poses merged from their keyframes above; only what differs is written here
  - <<: *error_phase_2
    name: Reswing_2
    duration: 0.4
  - <<: *arm_pushing_3
    name: Reswing_3
    stiffness: *stiff_arms
    abort: &reswing_abort  # the motion's own bounds (a pike on the head is above ArmPushing's 160 deg)
      pitch: [-10.0, 180.0]
      roll: [-90.0, 90.0]
    compensation: []  # none (as tuned; ArmPushing_3 and _4 compensate the HipYawPitch lag)
  - <<: *arm_pushing_4
    name: Reswing_4
    abort: *reswing_abort
    compensation: []
# PullFeetUnder also for a slow riser (2026-12-21, not B-Human's): a robot whose push wait ran out
# at 70-73 deg, or held barely, rising at less than 42 deg/s, tips back out of the squat later
# (ReduceVel_7 to Sit_10); with its feet pulled under first it stands (dr seeds 7000-7199: 5 gained,
# none lost; a fast riser caught at -49 deg/s fell forward; docs/methods.md)
- if: {any: [{var: torso_pitch, min: 75.0}, {all: [{var: torso_pitch, min: 66.0}, {var: pitch_rate, min: -42.0}]}]}
  then:
  - name: PullFeetUnder
    duration: 0.2
    left_arm: [0.0, null, null, null, null, null]
    right_arm: [0.0, null, null, null, null, null]
    left_leg: [-54.24, -19.8, -88.0, 121.0, -40.0, 5.0]
    right_leg: [null, 19.37, -88.0, 121.0, -30.0, 6.92]
    abort:
      pitch: [-10.0, 160.0]
      roll: [-90.0, 90.0]
    # until 65 deg (was 70, 2026-12-22): a robot still at 67-69 deg and rising at 20-40 deg/s when
    # the wait ended stalled at 54 deg in PushingWithArmsFromGround_5's pose and fell forward in
    # ReduceVel_7; five degrees more in the squat carry it through (dr 7600-7799, unseen: 187 ->
    # 192 first attempts, none lost; 64-67 deg gave the same; docs/methods.md)
    wait:
      until: {var: torso_pitch, max: 65.0}
      max: 0.5
      cancel: 8
# ArmsPushBack (2026-12-20, not B-Human's): a robot that hangs on all fours, torso still pitched
# 64 deg or more and not rising, would cross PushingWithArmsFromGround_5's 62 deg bound; stiff arms
# push the torso back first (dr training seeds 7000-7059: 53 -> 56 of 60; docs/methods.md)
- if: {all: [{var: torso_pitch, min: 64.0}, {var: pitch_rate, min: -20.0}]}
  then:
  - name: ArmsPushBack
    duration: 0.3
    left_arm: [35.0, 10.0, null, null, null, null]
    right_arm: [35.0, -10.0, null, null, null, null]
    # the legs hold PullFeetUnder's squat, both ankles dorsiflexed to -42 (PullFeetUnder: -40 / -30):
    # the hanging robot stands on its toes with the heels up, and the few degrees carry its CoM back
    # behind the toes (dr seeds 7000-7099 88 -> 94, 7100-7199 85 -> 91; -35: 1 of the 11 that play
    # this keyframe stand, -40..-45: 10, -50: 7, -60: 0; docs/methods.md)
    left_leg: [-54.24, -19.8, -88.0, 121.0, -42.0, 5.0]
    right_leg: [null, 19.37, -88.0, 121.0, -42.0, 6.92]
    stiffness: {LShoulderPitch: 1.0, LShoulderRoll: 1.0, LElbowYaw: 1.0, LElbowRoll: 1.0, RShoulderPitch: 1.0, RShoulderRoll: 1.0, RElbowYaw: 1.0,
      RElbowRoll: 1.0}
    abort:
      pitch: [-10.0, 160.0]
      roll: [-90.0, 90.0]
    wait:
      until: {var: torso_pitch, max: 60.0}
      max: 0.5
      cancel: 8
- name: PushingWithArmsFromGround_5
  duration: 0.25
  head: [-0.0, -30.0]
  left_arm: [60.0, 20.0, null, null, null, null]
  right_arm: [60.0, -20.0, null, null, null, null]
  left_leg: [-50.0, 0.0, -70.0, 100.0, -15.0, -5.0]
  right_leg: [null, 0.0, -70.0, 100.0, -15.0, 5.0]
  stiffness: {LShoulderPitch: 0.2, LShoulderRoll: 0.2, LElbowYaw: 0.2, LElbowRoll: 0.2, LWristYaw: 0.2, LHand: 0.2, RShoulderPitch: 0.2, RShoulderRoll: 0.2,
    RElbowYaw: 0.2, RElbowRoll: 0.2, RWristYaw: 0.2, RHand: 0.2}
  abort:
    pitch: [-10.0, 62.0]
    roll: [-50.0, 50.0]
  wait:
    until: {var: torso_pitch, max: 45.0}
    max: 1.0
    cancel: 8
  balance:
    setpoint_mm: [50.0, 0.0]
    pitch:
      p: 2.0
      p_boost_max: 0.0
      d: 0.3
      d_boost_max: 0.0
      positive: [70.0, 0.0, 0.0]
      negative: [-50.0, 0.0, 0.0]
      joints: {LAnklePitch: 1.0, RAnklePitch: 1.0}
    roll:
      p: 0.0
      p_boost_max: 0.0
      d: 0.0
      d_boost_max: 0.0
      positive: [60.0, 0.0, 0.0]
      negative: [-50.0, 0.0, 0.0]
      joints: {}
- if: {var: torso_pitch, max: 40.0}
  then:
  - name: ReduceVel_6
    duration: 0.3
    head: [-0.0, -30.0]
    left_arm: [60.0, 20.0, null, null, null, null]
    right_arm: [60.0, -20.0, null, null, null, null]
    left_leg: [-40.0, 0.0, -65.0, 121.04, -35.0, -10.0]
    right_leg: [null, 0.0, -65.0, 121.47, -35.0, 10.0]
    abort:
      pitch: [-60.0, 45.0]
      roll: [-50.0, 50.0]
    compensation: []
    balance:
      setpoint_mm: [20.0, 0.0]
      pitch:
        p: 1.0
        p_boost_max: 1.0
        d: 2.0
        d_boost_max: 0.0
        positive: [15.0, 2.0, 1.0]
        negative: [-15.0, 2.0, 1.0]
        joints: {LAnklePitch: 1.0, RAnklePitch: 1.0, LHipPitch: 1.0, RHipPitch: 1.0, RAnkleRoll: -0.5, LAnkleRoll: 0.5}
      roll:
        p: 0.0
        p_boost_max: 0.0
        d: 0.0
        d_boost_max: 0.0
        positive: [60.0, 2.0, 1.0]
        negative: [-50.0, 2.0, 1.0]
        joints: {}
  elif:
  # ReduceVel_7 after PullFeetUnder (2026-12-22, not B-Human's): a robot that needed its feet pulled
  # under and is still above 40 deg tips back out of the squat or crosses the bound (10 of the 13 dr
  # front evaluation failures came this way); ankles dorsiflexed to -50 instead of -40 keep its CoM
  # over the feet (dr seeds 7000-7199 190 -> 192, 7200-7399 187 -> 192, demo 7000-7099 97 -> 99;
  # docs/methods.md)
  - if: {var: played, keyframe: PullFeetUnder, min: 1}
    then:
    - &reduce_vel_7  # the else branch merges it with B-Human's ankles
      name: ReduceVel_7
      duration: 0.3
      head: [-0.0, -30.0]
      left_arm: [60.0, 20.0, null, null, null, null]
      right_arm: [60.0, -20.0, null, null, null, null]
      left_leg: [-40.0, 0.0, -65.0, 121.04, -50.0, -10.0]
      right_leg: [null, 0.0, -65.0, 121.47, -50.0, 10.0]
      abort:
        pitch: [-60.0, 45.0]
        roll: [-50.0, 50.0]
      compensation:
      - joint: LHipYawPitch
        min: 0.0
        max: 20.0
        targets: {LHipPitch: 1.0, RHipPitch: 1.0}
      balance:
        setpoint_mm: [0.0, 0.0]
        pitch:
          p: 1.0
          p_boost_max: 1.0
          d: 2.0
          d_boost_max: 0.0
          positive: [15.0, 2.0, 1.0]
          negative: [-15.0, 2.0, 1.0]
          joints: {LAnklePitch: 1.0, RAnklePitch: 1.0, LHipPitch: 1.0, RHipPitch: 1.0, RAnkleRoll: -0.5, LAnkleRoll: 0.5}
        roll:
          p: 0.0
          p_boost_max: 0.0
          d: 0.0
          d_boost_max: 0.0
          positive: [60.0, 2.0, 1.0]
          negative: [-50.0, 2.0, 1.0]
          joints: {}
  else:
  - <<: *reduce_vel_7  # B-Human's ReduceVel_7: the same but for the ankles at -40
    left_leg: [-40.0, 0.0, -65.0, 121.04, -40.0, -10.0]
    right_leg: [null, 0.0, -65.0, 121.47, -40.0, 10.0]
- name: ReduceVel_9
  duration: 0.3
  head: [0.0, -15.0]
  left_arm: [75.0, 10.1, -100.0, -8.2, -90.0, 0.0]
  right_arm: [75.0, -10.1, 100.0, 8.2, 90.0, 0.0]
  left_leg: [0.0, 0.0, -55.0, 121.04, -67.8, 0.0]
  right_leg: [null, 0.0, -55.0, 121.47, -67.8, 0.0]
  abort:
    pitch: [-60.0, 45.0]
    roll: [-50.0, 50.0]
  compensation:
  - joint: LHipYawPitch
    min: 1.0
    max: 30.0
    targets: {LHipPitch: 1.0, RHipPitch: 1.0}
  balance:
    setpoint_mm: [20.0, 0.0]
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
- name: Sit_10
  duration: 0.2
  head: [0.0, 0.0]
  left_arm: [90.0, 7.0, -80.0, -2.5, -90.0, 0.0]
  right_arm: [90.0, -7.0, 80.0, 2.5, 90.0, 0.0]
  left_leg: [0.0, 0.0, -55.0, 121.0, -67.8, 0.0]
  right_leg: [null, 0.0, -55.0, 121.0, -67.8, 0.0]
  abort:
    pitch: [-35.0, 45.0]
    roll: [-30.0, 30.0]
  wait:
    until: {var: pitch_rate, min: -16.67, max: 16.67}
    max: 1.0
    cancel: 8
  compensation:
  - joint: LHipYawPitch
    min: 1.0
    max: 25.0
    targets: {LHipPitch: 0.75, RHipPitch: 0.75}
  balance:
    setpoint_mm: [10.0, 0.0]
    pitch:
      p: 0.0
      p_boost_max: 0.0
      d: 1.0
      d_boost_max: 1.0
      positive: [30.0, 2.0, 1.0]
      negative: [-15.0, 2.0, 1.0]
      joints: {LAnklePitch: 1.0, RAnklePitch: 1.0, LHipPitch: 0.5, RHipPitch: 0.5}
    roll:
      p: 0.0
      p_boost_max: 0.0
      d: 1.0
      d_boost_max: 0.0
      positive: [60.0, 2.0, 1.0]
      negative: [-50.0, 2.0, 1.0]
      joints: {LAnkleRoll: 1.0, RAnkleRoll: 1.0}
- name: Stand_11
  duration: 0.5
  head: [0.0, 0.0]
  left_arm: [null, null, 0.0, null, null, null]
  right_arm: [null, null, 0.0, null, null, null]
  left_leg: [0.0, 0.0, -21.3, 48.9, -27.6, 0.1]
  right_leg: [null, 0.0, -21.2, 49.0, -27.6, 0.0]
  abort:
    pitch: [-25.0, 30.0]
    roll: [-25.0, 30.0]
  compensation:
  - joint: LHipYawPitch
    min: 0.0
    max: 30.0
    targets: {LHipPitch: 0.6, RHipPitch: 0.6, LHipRoll: 0.167, RHipRoll: -0.167}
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
description: 'FrontFast (thesis 3.2): arms forward first, push up on the arms, rise, sit-to-stand. With a backup for high turf resistance: when
  the torso is still >= 75 deg after the push wait (the feet did not slide under the body), or still >= 66 deg and rising slower than
  42 deg/s, PullFeetUnder bends the knees fully and keeps the arms down, until the torso is <= 65 deg.'
