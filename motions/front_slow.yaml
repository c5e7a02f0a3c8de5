name: front_slow
description: 'The thesis''s slow Front (MISSION 3.2: arms back, rise, tip over, FromSplit as its continuation): from the belly
  the legs spread and pike onto the head and the feet, the arms are driven over the head (the legs stop them, and they push
  on the legs), and the hips open slowly so that the body tips back over the feet onto the seat; an arm still above the
  head is brought around the opened legs behind the back (the thesis''s arm backup); then the sit-up into the split
  (split_entry) and FromSplit. Not selected by the engine
  (front, the retry after front_fast, stands more robots of lab, demo and dr; docs/methods.md); run it with --first-motion
  front_slow.'
source: B-Human coderelease2018 getUpEngine.cfg frontFreeJoints (the motion the thesis's Front was built from), keyframes 0-5,
  converted; tuned in simulation on lab seeds 7000+ (the arms over the head from RightTuck_3 on, TipOver_5 in 2.0 s instead of
  0.8, its wait, ArmsBehind_6 instead of keyframes 6-7, full stiffness)
mirror: alternate
# The right leg tucks under and then straightens the pike under load (RightTuck_3, Pike_4): a hot right knee
# cannot, and the trunk stays on its head. When it is hot and the left is not, the first run is mirrored (demo
# tuning seeds 7000-7049: 17 -> 25 of 50 first attempts; lab and dr 7000-7049 unchanged; docs/methods.md).
spare_when_hot: RKneePitch
next: split_entry
stiffness: {head: 0.3, left_arm: 1.0, right_arm: 1.0, left_leg: 1.0, right_leg: 1.0}
abort:
  pitch: [-90.0, 180.0]
  roll: [-90.0, 90.0]
keyframes:
- name: ArmsBack_0
  duration: 0.5
  head: [0.0, 0.0]
  left_arm: &arms_back_left [107.8, 74.4, -35.7, -80.2, -90.0, 0.0]
  right_arm: &arms_back_right [98.6, -73.7, 5.1, 73.4, 90.0, 0.0]
  left_leg: [0.0, 0.0, 0.0, 0.0, 52.86, 0.0]
  right_leg: [null, 0.0, 0.0, 0.0, 53.4, 0.0]
- name: Spread_1
  duration: 0.3
  head: [0.0, 0.0]
  left_arm: *arms_back_left
  right_arm: *arms_back_right
  left_leg: [-65.62, 39.2, 27.73, -5.29, -11.4, 35.2]
  right_leg: [null, -43.2, 27.73, -5.8, -9.0, -35.8]
- name: LeftPike_2
  duration: 0.2
  head: [0.0, 0.0]
  left_arm: [116.8, -0.4, 111.0, -88.5, -90.0, 0.0]
  right_arm: [119.5, 18.0, -75.6, 88.5, 90.0, 0.0]
  left_leg: [-65.62, 41.5, -88.0, -3.8, 11.1, 32.4]
  right_leg: [null, -45.29, 25.9, -4.7, 17.1, -31.1]
# The arms go over the head (shoulder pitch -60) as the pike starts, not in B-Human's 2018 keyframes: with the arms
# along the back the trunk stays on its head and the feet and never tips back (five looks, docs/methods.md).
- name: RightTuck_3
  duration: 0.2
  head: [0.0, 0.0]
  left_arm: &arms_up_left [-60.0, 10.0, -90.0, -2.0, -90.0, 0.0]
  right_arm: &arms_up_right [-60.0, -10.0, 90.0, 2.0, 90.0, 0.0]
  left_leg: [-65.62, 40.1, -88.0, -5.29, 10.9, 32.6]
  right_leg: [null, -39.2, -88.0, 121.47, 13.6, -30.8]
- name: Pike_4
  duration: 0.4
  head: [0.0, 0.0]
  left_arm: *arms_up_left
  right_arm: *arms_up_right
  left_leg: [-65.62, 42.1, -88.0, -5.29, 11.9, 32.5]
  right_leg: [null, -45.29, -88.0, -5.9, 14.7, -23.1]
# The hips open and the legs close slowly: at 0.8 s (B-Human's) the calibrated robot's tip-over often stalls over the feet
# and falls forward onto the head again (first attempts on lab 7000-7019: 0.8 s 12/20, 1.0 s 16/20, 1.4 s 18/20, 2.0 s
# 20/20; 7000-7099 at 2.0 s 97/100). Opening the hips further (-50 or -40 deg) rolls the robot over onto its back.
- name: TipOver_5
  duration: 2.0
  head: [0.0, 0.0]
  left_arm: *arms_up_left
  right_arm: *arms_up_right
  left_leg: &seat_left [-29.3, -1.4, -68.1, -0.7, -22.6, 16.4]
  right_leg: &seat_right [null, -2.3, -74.4, 1.3, 0.1, -17.8]
  wait:
    until: {var: torso_pitch, max: 30.0}
    max: 0.6
    cancel: null
# The thesis's arm backup (MISSION 3.2: "keep the arm in front, move the legs far away, bring the arm around the
# legs"): an arm that stayed stretched above the head (a robot that fell with it there) is still up when the robot
# sits, and ArmsBehind_6 would swing it down onto the legs; the sit-up and FromSplit then tip the robot back. The legs
# open wide and the arm goes behind the back sideways, around them (front-arm-stretched, lab tuning seeds 7000-7049:
# 22 -> 50 of 50 first attempts, demo 7000-7019 2 -> 14 of 20; on `front` it never plays: lab, demo and dr 7000-7049
# unchanged; docs/methods.md). Only when seated: on its head (the tip-over stalled) the attempt is lost anyway.
- if:
    all:
    - {var: torso_pitch, max: 60.0}
    - any:
      - {var: joint_angle, joint: LShoulderPitch, max: 30.0}
      - {var: joint_angle, joint: RShoulderPitch, max: 30.0}
  then:
  - name: LegsFarAway
    duration: 0.4
    left_arm: [null, 76.0, -90.0, -2.0, -90.0, 0.0]
    right_arm: [null, -76.0, 90.0, 2.0, 90.0, 0.0]
    left_leg: [-29.3, 40.0, -68.1, -0.7, -22.6, 16.4]  # the seat's legs, hip rolls opened to 40 deg
    right_leg: [null, -40.0, -74.4, 1.3, 0.1, -17.8]
  - name: ArmsAroundLegs
    duration: 0.6
    left_arm: [115.0, 76.0, -90.0, -2.0, -90.0, 0.0]
    right_arm: [115.0, -76.0, 90.0, 2.0, 90.0, 0.0]
# Sitting: the arms behind the back, so that split_entry's sit-up finds the hands where back leaves them.
- name: ArmsBehind_6
  duration: 0.4
  head: [0.0, 0.0]
  left_arm: [115.0, 0.0, 20.0, -20.0, -30.0, 0.0]
  right_arm: [115.0, 0.0, -20.0, 20.0, 30.0, 0.0]
  left_leg: *seat_left
  right_leg: *seat_right
