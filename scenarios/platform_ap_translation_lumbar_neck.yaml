# Platform AP translation with lumbar and neck control (SCIENCE.md 6.2b, van Drunen et al.;
# issue 4 item 5): the 6-DOF platform moves the clamped pelvis in anterior-posterior
# translation over 0.2-10 Hz, the upper body is free, and the output is the trunk and head
# rotation (and their transfer functions from the platform acceleration, `occusim tf`).
#
# Model: occupant_m50 (pelvis, one-pivot L4/L5, rigid trunk with T1 fixed to it, the neck chain
# with its 72 muscles, passive arms and legs; no seat or contact): the simplest trunk that
# answers the question until the full-body rig lands (issue 3), when this scenario should move
# to it. The pelvis is the root and follows the platform exactly (its clamp). Posture:
# kneeling-seated (models/postures/kneeling_seated.yaml, copied: trunk upright, arms crossed
# over the chest; the legs hang from the hips, no knee support without contact).
#
# Input (ASSUMED amplitude: SCIENCE.md gives the band, not the level): a multisine of the
# pelvis x displacement, 0.2-10 Hz, 30 lines spread log-uniformly on a 10 s period (26
# distinct lines on the 0.1 Hz grid), 3 mm r.m.s., equal displacement per line (so the
# acceleration grows as f^2: 0.005 m/s^2 at 0.2 Hz, 3.3 m/s^2 at 10 Hz per line). A
# position-level multisine is periodic for all t (so is an integrated one, signal.h). 10 s of settling on the still platform (the
# passive arms and the neck take several seconds to come to rest), then three periods; the
# transfer functions use the third (`occusim tf ... --skip 2`: the second and third agree
# within 10 % at 0.2 Hz and 2 % above 1 Hz).
#
# Controllers: the lumbar one-pivot controller at L4-L5 with its default (ASSUMED) gains
# (docs/controllers.md 5.6), and the Happee neck (VCR + CCR, balance, 1 % cocontraction) on the
# chain head .. T1. Both take their references at creation: the posture below.
#
#   occusim run scenarios/platform_ap_translation_lumbar_neck.yaml
#   occusim tf runs/platform_ap_translation_lumbar_neck --in pelvis.acc.x --out trunk.rot.z \
#       --scenario scenarios/platform_ap_translation_lumbar_neck.yaml --input pelvis.x --skip 2
name: platform_ap_translation_lumbar_neck
description: pelvis AP translation 0.2-10 Hz, lumbar L4/L5 + Happee neck control, trunk and head rotation
model: ../models/occupant_m50.urdf
base: fixed
gravity: sitting
settle: 10
duration: 30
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
  - motion: pelvis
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
    - pelvis.pos.x
    - pelvis.acc.x
    - trunk.rot.z
    - trunk.rot.x
    - head.rot.z
    - head.rot@trunk.z
    - joint.L4-L5.rot.z
    - trunk_com.pos@pelvis.x
    - head_cg.pos@pelvis.x
    - ctrl.lumbar.*
    - ctrl.happee.*
