# Thorax pushing machine (SCIENCE.md 6.2a): a rod at T10 pushes the back of the kneeling-seated
# occupant (pelvis clamped) with a 60 N preload plus a multisine up to 15 Hz (20 N r.m.s.); the
# lumbar controller keeps the trunk up. Output: trunk displacement per unit force (admittance):
# occusim tf RUN --in ctrl... (docs/results.md, "Thorax push").
name: thorax_push_kneeling_clamped
description: thorax push at T10, 60 N preload + multisine to 15 Hz, pelvis clamped, lumbar control
model: ../models/occupant_m50.urdf
seat: ../seats/thorax_pusher.yaml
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
  - load: push_rod
    fx: 60
  - load: push_rod
    fx: {signal: multisine, amplitude: 20, f_min: 0.2, f_max: 15, period: 10, lines: 40, seed: 9}
controllers:
  - kind: lumbar
    joint: L4-L5
  - kind: happee
    head: head
    base: T1
output:
  rate: 200
  channels:
    - contact.rod_t10.force.*
    - push_rod.pos.x
    - t10_posterior.pos.*
    - trunk.rot.z
    - head.rot.z
