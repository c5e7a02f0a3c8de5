name: front
description: 'The front get-up run after a failed front_fast: the same swing (its timing carries the robot over the pike) with an arm backup:
  an arm that did not come forward (shoulder pitch still >= 75 deg after the elbows bend; nominally <= 61 deg there) -> legs far apart, the arm
  swung around them, forward again, then the swing. From ArmPushing_3 on it is front_fast''s swing with its backups (PullFeetUnder,
  ArmsPushBack), so that a retry meets the same rescues as the first attempt.'
source: Derived for this project from motions/front_fast.yaml (B-Human coderelease2019 mofs.front) after the thesis Front (MISSION 3.2); tuned
  in simulation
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
- name: ErrorPhase_2
  duration: 0.2
  head: [0.0, -30.0]
  left_arm: [-13.9, 68.2, -119.5, -65.0, -90.0, 0.0]
  right_arm: [-13.5, -67.9, 119.5, 65.0, 90.0, 0.0]
  left_leg: [0.3, -1.6, -57.6, 41.7, -68.0, 4.5]
  right_leg: [null, -0.6, -57.2, 42.7, -67.97, 0.3]
  abort:
    pitch: [-10.0, 180.0]
    roll: [-90.0, 90.0]
- if:
    any:
    - {var: joint_angle, joint: LShoulderPitch, min: 75.0}
    - {var: joint_angle, joint: RShoulderPitch, min: 75.0}
  then:
  - name: legs_far_away
    duration: 0.4
    left_leg: [0.0, 40.0, -30.0, 0.0, 0.0, -20.0]
    right_leg: [null, -40.0, -30.0, 0.0, 0.0, 20.0]
    abort:
      pitch: [-10.0, 180.0]
      roll: [-60.0, 60.0]
  - name: arms_around
    duration: 0.5
    left_arm: [90.0, 76.0, 0.0, -5.0, -90.0, 0.0]
    right_arm: [90.0, -76.0, 0.0, 5.0, 90.0, 0.0]
    abort:
      pitch: [-10.0, 180.0]
      roll: [-60.0, 60.0]
  - name: arms_forward_again
    duration: 0.4
    left_arm: [-13.9, 68.2, -119.5, -11.1, -90.0, 0.0]
    right_arm: [-13.5, -67.9, 119.5, 8.0, 90.0, 0.0]
    left_leg: [-3.9, -0.2, -84.6, 121.0, -52.9, 2.3]
    right_leg: [null, -0.7, -80.2, 121.0, -47.9, 2.2]
    abort:
      pitch: [-10.0, 180.0]
      roll: [-60.0, 60.0]
# From ArmPushing_3 on: front_fast's swing with its backups (PullFeetUnder, ArmsPushBack), taken
# from front_fast.yaml itself, so that a retry meets the same rescues as the first attempt and an
# edit there reaches both.
- include: {motion: front_fast, from: ArmPushing_3}
