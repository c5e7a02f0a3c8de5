name: split_entry
description: 'from a static split (sitting, legs spread, leaning back on the hands): the sit-up and split keyframes of back, so that from_split
  starts with the momentum it expects'
source: B-Human coderelease2019 mofs.back lines 14-15 (the same as motions/back.yaml)
next: from_split
stiffness: {head: 0.2, left_arm: 0.6, right_arm: 0.6, left_leg: 0.9, right_leg: 0.9}
abort:
  pitch: [-80.0, 50.0]
  roll: [-70.0, 70.0]
keyframes:
- name: BackSitUp_14
  duration: 0.3
  head: [0.0, 29.5]
  left_arm: [115.0, 0.0, 20.0, -20.0, -30.0, 0.0]
  right_arm: [115.0, 0.0, -20.0, 20.0, 30.0, 0.0]
  left_leg: [-60.0, 30.0, -88.0, 87.0, 44.0, 4.0]
  right_leg: [null, -24.0, -88.0, 104.0, 33.0, 1.0]
  abort:
    pitch: [-80.0, 50.0]
    roll: [-70.0, 70.0]
- name: Splitt_15
  duration: 0.25
  head: [0.0, 29.5]
  left_arm: [119.5, 7.8, -71.1, -31.4, -90.0, 0.0]
  right_arm: [119.5, -0.4, 87.5, 22.2, 90.0, 0.0]
  left_leg: [-65.62, 18.6, -88.0, 75.5, 51.6, -4.8]
  right_leg: [null, -10.7, -88.0, 73.0, 52.2, 7.6]
  abort:
    pitch: [-40.0, 40.0]
    roll: [-70.0, 70.0]
