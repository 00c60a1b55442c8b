# 6-DOF platform, AP translation 0.2-10 Hz with the pelvis clamped, kneeling-seated (SCIENCE.md
# 6.2b; van Drunen et al. 2015): the lumbar L4/L5 controller and the Happee neck controller keep
# the upper body up; trunk and head rotation and translation are the outputs (occusim tf from
# platform acceleration). The full-body version of platform_ap_translation_lumbar_neck.yaml.
name: platform_ap_translation_clamped
description: platform AP translation 0.2-10 Hz, pelvis clamped, lumbar + neck controllers
model: ../models/occupant_m50.urdf
seat: ../seats/motion_platform.yaml
gravity: sitting
settle: {max: 10 s, min: 0.3 s, speed: 5 mm/s, damping: 1}
duration: 20
step: 1 ms
posture:
  units: deg
  L4-L5: [0, 0, 0]
  hip_r: [-5, 0, 60]
  hip_l: [5, 0, 60]
  knee_r: 110
  knee_l: 110
  ankle_r: -30
  ankle_l: -30
  shoulder_r: [20, 0, 30]
  shoulder_l: [-20, 0, 30]
  elbow_r: 110
  elbow_l: 110
inputs:
  - motion: platform
    x: {signal: multisine, amplitude: 3 mm, f_min: 0.2, f_max: 10, period: 10, lines: 30, seed: 7}
controllers:
  - kind: lumbar
    joint: L4-L5
  - kind: happee
    head: head
    base: T1
output:
  rate: 200
  channels:
    - platform.pos.x
    - platform.acc.x
    - pelvis.pos@platform.*
    - trunk.rot.z
    - head.rot.z
    - head.pos.x
    - trunk_com.pos.x
    - head.rot@trunk.z
    - trunk_com.pos@platform.x
    - head_cg.pos@platform.x
    - contact.clamp_*.force.*
