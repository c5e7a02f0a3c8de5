name: back
source: B-Human coderelease2019 getUpEngine.cfg mofs.recoverFast + mofs.back
next: from_split
# Every other attempt runs mirrored, and from_split with it: the split then pulls the left leg in
# instead of the right. A knee the firmware has softened (over 70 C) can stall there with its foot
# loaded and tip the robot back on every attempt of one side (docs/methods.md, "The back's
# mirrored retry"); the retry pulls the other knee.
mirror: alternate
# The plain side's split pulls the right knee: when it is over 70 C and 5 C hotter than the left,
# the first run is mirrored instead (and the other way round), then sides alternate.
spare_when_hot: RKneePitch
stiffness: {head: 0.2, left_arm: 0.6, right_arm: 0.6, left_leg: 0.9, right_leg: 0.9}
abort:
  pitch: &id001 [-180.0, 10.0]
  roll: [-90.0, 90.0]
keyframes:
- name: recover
  # 0.1 s (B-Human 0.4, here 0.2 until 2026-12-21): the robot lies still here; at the 2.5 ms step the
  # back's median time_to_stand was 4.05 s, over the 4.0 s bound, and a shorter recover cost no
  # tuning seed 7000+ its stand (docs/methods.md, "The back's recover")
  duration: 0.1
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
  head: [0.0, 29.5]
  left_arm: [119.02, 38.41, 2.11, -78.4, -90.0, 0.0]
  right_arm: [119.5, -50.19, -7.3, 88.5, 90.0, 0.0]
  left_leg: [-0.69, 3.48, 20.61, 88.48, 7.18, 4.54]
  right_leg: [null, -0.33, 23.13, 86.84, 4.99, -0.18]
  abort:
    pitch: [-180.0, 10.0]
    roll: [-90.0, 90.0]
- name: ErrorPhase_1
  duration: 0.2
  head: [0.0, 29.5]
  left_arm: [118.94, 8.08, 2.72, -71.98, -90.0, 0.0]
  right_arm: [119.5, -9.06, -5.01, 72.86, 90.0, 0.0]
  left_leg: [-0.6, 3.48, 18.23, 89.45, 7.97, 4.62]
  right_leg: [null, -0.33, 20.84, 87.46, 5.78, -0.1]
  abort:
    pitch: [-180.0, 10.0]
    roll: [-90.0, 90.0]
- if:
    all:
    - {var: arm_error_left, min: 20.0}
    - {var: arm_error_right, min: 20.0}
  then:
  - name: ErrorPhase_2
    duration: 0.2
    head: [0.0, 29.5]
    left_arm: [65.0, 50.0, 2.72, -71.98, null, null]
    right_arm: [65.0, -50.0, -2.72, 71.98, null, null]
    left_leg: [null, null, null, null, null, null]
    right_leg: [null, null, null, null, null, null]
    abort:
      pitch: [-180.0, 10.0]
      roll: [-90.0, 90.0]
  - name: ErrorPhase_3
    duration: 0.5
    head: [0.0, 29.5]
    left_arm: [118.0, 50.0, null, null, null, null]
    right_arm: [118.0, -50.0, null, null, null, null]
    left_leg: [null, null, null, null, null, null]
    right_leg: [null, null, null, null, null, null]
    abort:
      pitch: [-180.0, 10.0]
      roll: [-90.0, 90.0]
  elif:
  - if: {var: arm_error_left, min: 20.0}
    then:
    - name: ErrorPhase_4
      duration: 0.2
      head: [0.0, 29.5]
      left_arm: [65.0, 50.0, 2.72, -71.98, null, null]
      right_arm: [null, null, null, null, null, null]
      left_leg: [null, null, null, null, null, null]
      right_leg: [null, null, null, null, null, null]
      abort:
        pitch: [-180.0, 10.0]
        roll: [-90.0, 90.0]
    - name: ErrorPhase_5
      duration: 0.5
      head: [1.23, 29.5]
      left_arm: [118.0, 50.0, null, null, null, null]
      right_arm: [null, null, null, null, null, null]
      left_leg: [null, null, null, null, null, null]
      right_leg: [null, null, null, null, null, null]
      abort:
        pitch: [-180.0, 10.0]
        roll: [-90.0, 90.0]
  - if: {var: arm_error_right, min: 20.0}
    then:
    - name: ErrorPhase_6
      duration: 0.2
      head: [0.0, 29.5]
      left_arm: [null, null, null, null, null, null]
      right_arm: [65.0, -50.0, -2.72, 71.98, null, null]
      left_leg: [null, null, null, null, null, null]
      right_leg: [null, null, null, null, null, null]
      abort:
        pitch: [-180.0, 10.0]
        roll: [-90.0, 90.0]
    - name: ErrorPhase_7
      duration: 0.5
      head: [0.0, 29.5]
      left_arm: [null, null, null, null, null, null]
      right_arm: [118.0, -50.0, null, null, null, null]
      left_leg: [null, null, null, null, null, null]
      right_leg: [null, null, null, null, null, null]
      abort:
        pitch: [-180.0, 10.0]
        roll: [-90.0, 90.0]
- if: {var: arm_error_right, min: 20.0}
  then:
  - name: ErrorPhase_8
    duration: 0.3
    head: [0.0, 29.5]
    left_arm: [119.5, 12.0, 5.0, -85.0, -30.0, 0.0]
    right_arm: [null, null, null, null, null, null]
    left_leg: [0.0, 20.0, 15.0, 25.0, 50.0, 0.0]
    right_leg: [null, 0.0, 25.0, 35.0, 50.0, 0.0]
    'off': [RShoulderPitch, RShoulderRoll, RElbowYaw, RElbowRoll, RWristYaw, RHand]
    abort:
      pitch: [-180.0, 10.0]
      roll: [-90.0, 90.0]
  - name: ArmPushing_9
    duration: 0.3
    head: [0.0, 29.5]
    left_arm: [119.5, 12.0, 5.0, -85.0, -30.0, 0.0]
    right_arm: [null, null, null, null, null, null]
    left_leg: [0.0, 15.0, -65.0, 57.0, 52.86, 0.0]
    right_leg: [null, 0.0, -65.0, 57.0, 53.4, 0.0]
    'off': [RShoulderPitch, RShoulderRoll, RElbowYaw, RElbowRoll, RWristYaw, RHand]
    abort:
      pitch: [-110.0, 10.0]
      roll: [-90.0, 90.0]
    wait:
      until: {var: torso_pitch, min: -70.0}
      max: 1.0
      cancel: 8
  elif:
  - if: {var: arm_error_left, min: 20.0}
    then:
    - name: ErrorPhase_10
      duration: 0.3
      head: [0.0, 29.5]
      left_arm: [null, null, null, null, null, null]
      right_arm: [119.5, -12.0, -5.0, 85.0, 30.0, 0.0]
      left_leg: [0.0, 0.0, 25.0, 35.0, 50.0, 0.0]
      right_leg: [null, -15.0, 15.0, 25.0, 50.0, 0.0]
      'off': [LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll, LWristYaw, LHand]
      abort:
        pitch: [-180.0, 10.0]
        roll: [-90.0, 90.0]
    - name: ArmPushing_11
      duration: 0.3
      head: [0.0, 29.5]
      left_arm: [null, null, null, null, null, null]
      right_arm: [119.5, -12.0, -5.0, 85.0, 30.0, 0.0]
      left_leg: [0.0, 0.0, -65.0, 57.0, 52.86, 0.0]
      right_leg: [null, -15.0, -65.0, 57.0, 53.4, 0.0]
      'off': [LShoulderPitch, LShoulderRoll, LElbowYaw, LElbowRoll, LWristYaw, LHand]
      abort:
        pitch: [-110.0, 10.0]
        roll: [-90.0, 90.0]
      wait:
        until: {var: torso_pitch, min: -70.0}
        max: 1.0
        cancel: 8
  else:
  - name: ErrorPhase_12
    duration: 0.3
    head: [0.0, 29.5]
    left_arm: &push_arm_l [119.5, 12.0, 5.0, -85.0, -30.0, 0.0]
    right_arm: &push_arm_r [119.5, -12.0, -5.0, 85.0, 30.0, 0.0]
    left_leg: &legs_up_l [0.0, 0.0, 25.0, 35.0, 50.0, 0.0]
    right_leg: &legs_up_r [null, 0.0, 25.0, 35.0, 50.0, 0.0]
    abort:
      pitch: [-180.0, 10.0]
      roll: [-90.0, 90.0]
  - name: ArmPushing_13
    # abort pitch -110 (was -95) in all ArmPushing keyframes: with a 2 ms step or a converged
    # solver the trunk tips 1-9 deg further back here and still gets up (docs/physics.md "Solver convergence")
    duration: 0.3
    head: [0.0, 29.5]
    left_arm: *push_arm_l
    right_arm: *push_arm_r
    left_leg: &legs_down_l [0.0, 0.0, -55.0, 57.0, 52.86, 0.0]
    right_leg: &legs_down_r [null, 0.0, -55.0, 57.0, 53.4, 0.0]
    abort:
      pitch: [-110.0, 10.0]
      roll: [-90.0, 90.0]
    wait:
      # ... or until the trunk rolls back past -105 deg: the push has failed, swing the legs again.
      # -78 (was -70): with the converged solver the arms lift the trunk slower, and the last 8 deg
      # only cost time; tuning seeds 7000+ stood as often or more (docs/methods.md, "The back's waits")
      until:
        any:
        - {var: torso_pitch, min: -78.0}
        - {var: torso_pitch, max: -105.0}
      max: 1.0
      cancel: null
# The leg swing lifted the trunk too little and it rolled back onto the arms (downhill, weak
# elbows: they stall 12 deg short of their request even at stiffness 1.0 under that load). Raise
# the legs again and swing them down once more: the new momentum unloads the elbows, which then
# straighten. The bound is wider here because this is the rescue of that state.
- if: {var: torso_pitch, max: -100.0}
  then:
  # ErrorPhase_12's pose (legs raised), then ArmPushing_13's (legs swung down)
  - name: ReSwing_13c
    duration: 0.25
    head: [0.0, 29.5]
    left_arm: *push_arm_l
    right_arm: *push_arm_r
    left_leg: *legs_up_l
    right_leg: *legs_up_r
    stiffness: {arms: 1.0}
    abort:
      pitch: [-130.0, 10.0]
      roll: [-90.0, 90.0]
  - name: ArmPushing_13d
    duration: 0.3
    head: [0.0, 29.5]
    left_arm: *push_arm_l
    right_arm: *push_arm_r
    left_leg: *legs_down_l
    right_leg: *legs_down_r
    abort:
      pitch: [-130.0, 10.0]
      roll: [-90.0, 90.0]
    wait:
      until: {var: torso_pitch, min: -70.0}
      max: 1.0
      cancel: null
# The arms did not push the trunk up to -70 deg within the wait (it rocks on the wrists at -85..-95
# with the elbows short of their request at stiffness 0.6): push again at full arm stiffness and
# wait once more, instead of a sit-up without the height it needs (it falls back).
- if: {var: torso_pitch, max: -80.0}
  then:
  - name: ArmPushing_13b
    duration: 0.2
    head: [0.0, 29.5]
    left_arm: *push_arm_l
    right_arm: *push_arm_r
    left_leg: *legs_down_l
    right_leg: *legs_down_r
    stiffness: {arms: 1.0}
    abort:
      pitch: [-110.0, 10.0]
      roll: [-90.0, 90.0]
    wait:
      until: {var: torso_pitch, min: -70.0}
      max: 1.0
      cancel: null
- name: BackSitUp_14
  duration: 0.3
  stiffness: {arms: 0.6}  # the motion's arm stiffness again, after the second pushes' 1.0 (changes persist)
  head: [0.0, 29.5]
  left_arm: [115.0, 0.0, 20.0, -20.0, -30.0, 0.0]
  right_arm: [115.0, 0.0, -20.0, 20.0, 30.0, 0.0]
  left_leg: [-60.0, 30.0, -88.0, 87.0, 44.0, 4.0]
  right_leg: [null, -24.0, -88.0, 104.0, 33.0, 1.0]
  abort:
    pitch: [-80.0, 50.0]
    roll: [-90.0, 90.0]
- name: Splitt_15
  duration: 0.25
  head: [0.0, 29.5]
  left_arm: [119.5, 7.8, -71.1, -31.4, -90.0, 0.0]
  right_arm: [119.5, -0.4, 87.5, 22.2, 90.0, 0.0]
  left_leg: [-65.62, 18.6, -88.0, 75.5, 51.6, -4.8]
  right_leg: [null, -10.7, -88.0, 73.0, 52.2, 7.6]
  abort:
    pitch: [-50.0, 40.0]  # -40 aborted robots sitting still at -40 that ArmPush_16 lifts
    roll: [-70.0, 70.0]
  # The thesis's wait at the end of Back: the legs swung forward must have tipped the trunk
  # forward before FromSplit rises onto the left leg, or it falls back (slopes, weak knees).
  wait:
    until: {var: torso_pitch, min: -15.0}
    max: 0.5
    cancel: 8
# The wait ran out with the trunk still leaning back (sitting still at -17..-40 deg: a weak sit-up,
# downhill). The hands are on the ground behind the seat: straighten the elbows at full stiffness
# to push the trunk forward. (Reaching forward instead tips it, but HalfSplitt_0 then swings the
# arms back and loses the hands' support: it fell back.)
- if: {var: torso_pitch, max: -17.0}
  then:
  - name: ArmPush_16
    duration: 0.3
    head: [0.0, 29.5]
    left_arm: [119.5, 7.8, -71.1, -2.0, -90.0, 0.0]
    right_arm: [119.5, -0.4, 87.5, 2.0, 90.0, 0.0]
    left_leg: [null, null, null, null, null, null]
    right_leg: [null, null, null, null, null, null]
    stiffness: {arms: 1.0}
    abort:
      pitch: [-50.0, 40.0]
      roll: [-70.0, 70.0]
    wait:
      until: {var: torso_pitch, min: -15.0}
      max: 0.5
      cancel: 8
