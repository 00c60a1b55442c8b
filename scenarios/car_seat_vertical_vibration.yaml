# Seated occupant (occupant_m50, passive) on the compliant car seat under vertical seat vibration:
# a multisine floor acceleration, 0.5-20 Hz, 1 m/s^2 r.m.s. (SCIENCE.md 6.7). The occupant first
# settles into the seat to rest; the seat-to-head and seat-to-pelvis transmissibility follows from
# the recorded accelerations with occusim tf (docs/results.md, "Car seat"):
#   occusim tf DIR --in car_floor.acc.y --out head_cg.acc.y \
#       --scenario scenarios/car_seat_vertical_vibration.yaml --input car_floor.y
name: car_seat_vertical_vibration
description: car seat, vertical multisine 0.5-20 Hz, 1 m/s^2 rms, passive occupant
model: ../models/occupant_m50.urdf
seat: ../seats/car_seat.yaml
gravity: sitting
muscles: off
settle: {max: 4 s, min: 0.3 s, speed: 5 mm/s, damping: 1}
duration: 20               # one start-up period and one analysed period of the multisine
step: 1 ms
posture:
  units: deg
  L4-L5: [0, 0, -10]
  hip_r: [-5, 0, 70]
  hip_l: [5, 0, 70]
  knee_r: 65
  knee_l: 65
  ankle_r: -25
  ankle_l: -25
  shoulder_r: [0, 0, -25]   # arms hanging beside the trunk (no steering wheel in the rig)
  shoulder_l: [0, 0, -25]
  elbow_r: 5
  elbow_l: 5
inputs:
  - motion: car_floor
    y: {signal: multisine, amplitude: 1, f_min: 0.5, f_max: 20, period: 10, lines: 40, seed: 11,
        quantity: acceleration, sample_dt: 0.5 ms}
output:
  rate: 200
  channels:
    - car_floor.acc.y
    - pelvis.acc.*
    - trunk.acc.*
    - head_cg.acc.*
    - head.rot.z
    - trunk.rot.z
    - pelvis.pos@car_floor.*
    - contact.*.force.*
    - contact.*.pen
