# AIR-2 steering-servo angle controller (one per wheel module, 4 per motion controller, 12 in all).
# Format: tutorial_controller/fuzzy/definition.py. Incremental, as the chapter's servo controller: the
# output, scaled by law.gain, is added every step to the servo's commanded angle (clamped to its range).
# Unlike the chapter's servo (3 terms per input, one re-orientation speed), a steering module must swing a
# quarter turn quickly while the wheels wait and then settle within the sequencer's tolerance (0.02 rad)
# without overshoot, because the wheels only drive once every module is in tolerance:
#   e  = steering angle wanted - measured (rad). The servos turn within [-pi/2, pi/2], so |e| <= pi;
#        beyond 0.6 rad it is "big" and the angle is slewed at the top rate; Z is 0.15 rad wide.
#   ce = change of e per step (rad per 10 ms), from the servo encoder's rate (free motion's steering-rate
#        feedback): -beta_dot * dt. A servo turning at 2 rad/s changes e by 0.02 rad per step.
# Output: angle increment, normalised to [-1, 1] (five terms).
# Rules: out = e - ce damping: while the angle already closes on its target fast (e and ce of opposite
# signs) the increment drops a step, so the command does not run ahead of the servo and overshoot.
name: air2_steering
description: AIR-2 steering servo angle, incremental fuzzy controller with steering-rate damping
inputs:
  - name: e
    range: [-3.15, 3.15]
    terms:
      NB: [trapezoid, -3.15, -3.15, -0.6, -0.15]
      NS: [triangle, -0.6, -0.15, 0]
      Z: [triangle, -0.15, 0, 0.15]
      PS: [triangle, 0, 0.15, 0.6]
      PB: [trapezoid, 0.15, 0.6, 3.15, 3.15]
  - name: ce
    range: [-0.5, 0.5]
    terms:
      N: [trapezoid, -0.5, -0.5, -0.02, 0]
      Z: [triangle, -0.02, 0, 0.02]
      P: [trapezoid, 0, 0.02, 0.5, 0.5]
output:
  name: out
  range: [-1, 1]
  default: 0
  terms:
    NB: [triangle, -1, -1, -0.3]
    NS: [triangle, -1, -0.3, 0]
    Z: [triangle, -0.3, 0, 0.3]
    PS: [triangle, 0, 0.3, 1]
    PB: [triangle, 0.3, 1, 1]
rules:       # [e, ce, out]
  - [NB, N, NB]
  - [NB, Z, NB]
  - [NB, P, NS]
  - [NS, N, NS]
  - [NS, Z, NS]
  - [NS, P, Z]
  - [Z, N, NS]
  - [Z, Z, Z]
  - [Z, P, PS]
  - [PS, N, Z]
  - [PS, Z, PS]
  - [PS, P, PS]
  - [PB, N, PS]
  - [PB, Z, PB]
  - [PB, P, PB]
and: min
implication: min
aggregation: max
defuzzifier: centroid
resolution: 200
out_of_range: clamp
law:
  gain: 0.03                     # rad per step at out = 1: a 3 rad/s top slew at 100 Hz
  limits: [-1.5707963267948966, 1.5707963267948966]   # the servo's range
