# "Falling heads" (SCIENCE.md 6.6, Wochner et al. 2022): relaxed subject lying supine on a table with
# T1 at the table edge; the head rests on a trapdoor that is released without warning at t = 0;
# the head falls under its own weight until the reflexes stop it.
# Neck chain neck_m50, T1 fixed (the table holds the trunk), gravity supine: along -x (the face up): the trapdoor pushes the head along +x.
# Controller: none: muscles passive at their minimum activation (the reference for the controllers).
#
# TRAPDOOR EMULATION (until full-body contact lands): the trapdoor is a load on the head at
# head_cg (the head COM), along the gravity line, equal and opposite to the head's weight,
# m g = 4.3 kg x 9.81 m/s^2 = 42.183 N: a constant +m g (load 1) plus a step -m g (load 2).
# The step starts at 1 ms, not 0: during settling the loads hold their t = 0 values, so a step
# at 0 would already be off while settling. Loads are evaluated at the start of each 1 ms step,
# so the support acts over [0, 1 ms] and is gone from t = 1 ms: the release time is 1 ms.
# Limits of the emulation:
#   - the support carries the head's weight only, not the neck's (C1-C7 hang on T1 and the
#     muscles during settling, so the settled neck is already slightly sagged);
#   - it is a force at one point (the COM): it holds no moment, and it does not follow a table
#     surface (no contact, no friction; the head could drift sideways/forward while settling);
#   - the release is an ideal 1 ms force step, not a door opening under the head;
#   - the 40 deg cushion that stops the fall in the experiment cannot be emulated without
#     contact: nothing stops the head here except the neck, so late motion (after about 150-
#     200 ms) goes beyond what the experiment could show.
# Settling on the support until the head is at rest (every body below 0.2 mm/s and 0.001
# rad/s, 1-5 s; about 2 s), as the subject's head rests on the trapdoor before the release, and so
# that the reflex reference lengths (taken at t = 0) are the settled ones. (0.5 s, as before,
# released a head still swinging at 0.3 rad/s supine, 0.18 rad/s prone.)
name: falling_heads_supine_passive
description: falling heads, supine, passive (passive reference), trapdoor emulated by a released support force
model: ../models/neck_m50.urdf
base: fixed
gravity: supine
muscles: passive
settle: {max: 5 s, min: 1 s, speed: 0.2 mm/s, angular_speed: 0.001 rad/s}
duration: 0.4
step: 1 ms
inputs:
  - load: head           # trapdoor: constant support, + m g against gravity
    point: [0.0173, 0.063, 0]
    axes: world
    fx: 42.183
  - load: head           # release: - m g from t = 1 ms
    point: [0.0173, 0.063, 0]
    axes: world
    fx: {signal: step, amplitude: -42.183, start: 1 ms}
output:
  rate: 1000
  channels:
    - head.pos.x
    - head.pos.y
    - head.pos.z
    - head.rot.z
    - head_cg.pos.*
    - head_cg.acc.*
    - head.angacc.z
    - head.angvel.z
    - muscle.*.act
