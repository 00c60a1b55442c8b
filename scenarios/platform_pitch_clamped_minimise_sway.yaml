# The instruction "minimise sway" (SCIENCE.md 6.2b: about 50 % of platform rotation remains
# below 0.8 Hz), modelled as 1.5 x stiffer reflexive lumbar feedback. Otherwise as
# platform_pitch_clamped.yaml:
# 6-DOF platform, pitch about the L4/L5 centre 0.2-10 Hz with the pelvis clamped, kneeling-seated
# (SCIENCE.md 6.2b): platform rotation about z through the occupant's l4l5 point, lumbar and Happee
# neck controllers. Known results: with a neutral instruction trunk rotation exceeds platform
# rotation from 0.2 to 10 Hz; head rotation stays below 10 % of platform rotation up to 10 Hz.
name: platform_pitch_clamped_minimise_sway
description: platform pitch about L4/L5, 0.2-10 Hz, pelvis clamped, instruction 'minimise sway' (stiffer lumbar feedback)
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
    pivot: [-0.031724, 0.13009, 0]     # the l4l5 point in the platform frame at the start
    rz: {signal: multisine, amplitude: 0.5 deg, f_min: 0.2, f_max: 10, period: 10, lines: 30, seed: 8}
controllers:
  - kind: lumbar
    joint: L4-L5
    kp: 240            # N m/rad: 1.5 x the default reflexive gains for the instruction "minimise
    kv: 30             # sway" (assumption: the published gains are not available, docs/controllers.md)
  - kind: happee
    head: head
    base: T1
output:
  rate: 200
  channels:
    - platform.rot.z
    - platform.angacc.z
    - trunk.rot.z
    - head.rot.z
    - head.pos.x
    - trunk_com.pos.x
    - head.rot@trunk.z
    - contact.clamp_*.force.*
