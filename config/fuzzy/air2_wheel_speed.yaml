# AIR-2 brushless wheel-speed controller (one per wheel, 4 per motion controller, 12 in all).
# Format: tutorial_controller/fuzzy/definition.py. An incremental fuzzy PI: the output, scaled by law.gain,
# is added every control step to a correction of the wheel's speed command, which the motion controller
# adds to the inverse-kinematics feed-forward; the correction is clamped to law.limits (anti-windup).
#
# Inputs, in the wheel's own units (rad/s of wheel speed; the motion controller turns the body-velocity
# error of its feedback into each wheel's share through the kinematics):
#   e  = wheel speed demanded - wheel speed implied by the feedback (rad/s). AIR-2 inspects at <= 0.1 m/s,
#        i.e. <= 2 rad/s on a 0.05 m radius wheel, so errors beyond 0.6 rad/s are "big" (PB/NB shoulders)
#        and the Z term is narrow (0.2 rad/s, 10 % of the top speed) so the integral keeps working on the
#        last few percent: the target is a steady-state error <= 5 %.
#   ce = change of e per control step (rad/s per 10 ms at 100 Hz). The brushless motors reach their speed
#        in a few steps; 0.06 rad/s per step is a fast change.
# Output: correction increment, normalised to [-1, 1], seven terms so that big errors move fast and small
# ones gently (a 3x3 table like the servo's would either crawl or chatter here).
# Rules: the diagonal table of an incremental PI (MacVicar-Whelan): out index = e index + ce index,
# saturated; ce damps the increment while the error is already shrinking, which limits the overshoot the
# chapter reports for its fast motors.
name: air2_wheel_speed
description: AIR-2 brushless wheel speed, incremental fuzzy PI on the body-velocity feedback
inputs:
  - name: e
    range: [-4, 4]
    terms:
      NB: [trapezoid, -4, -4, -0.6, -0.2]
      NS: [triangle, -0.6, -0.2, 0]
      Z: [triangle, -0.2, 0, 0.2]
      PS: [triangle, 0, 0.2, 0.6]
      PB: [trapezoid, 0.2, 0.6, 4, 4]
  - name: ce
    range: [-1, 1]
    terms:
      NB: [trapezoid, -1, -1, -0.06, -0.02]
      NS: [triangle, -0.06, -0.02, 0]
      Z: [triangle, -0.02, 0, 0.02]
      PS: [triangle, 0, 0.02, 0.06]
      PB: [trapezoid, 0.02, 0.06, 1, 1]
output:
  name: out
  range: [-1, 1]
  default: 0
  terms:
    NB: [triangle, -1, -1, -0.5]
    NM: [triangle, -1, -0.5, -0.2]
    NS: [triangle, -0.5, -0.2, 0]
    Z: [triangle, -0.2, 0, 0.2]
    PS: [triangle, 0, 0.2, 0.5]
    PM: [triangle, 0.2, 0.5, 1]
    PB: [triangle, 0.5, 1, 1]
rules:       # [e, ce, out]
  - [NB, NB, NB]
  - [NB, NS, NB]
  - [NB, Z, NB]
  - [NB, PS, NM]
  - [NB, PB, NS]
  - [NS, NB, NB]
  - [NS, NS, NM]
  - [NS, Z, NS]
  - [NS, PS, Z]
  - [NS, PB, PS]
  - [Z, NB, NM]
  - [Z, NS, NS]
  - [Z, Z, Z]
  - [Z, PS, PS]
  - [Z, PB, PM]
  - [PS, NB, NS]
  - [PS, NS, Z]
  - [PS, Z, PS]
  - [PS, PS, PM]
  - [PS, PB, PB]
  - [PB, NB, PS]
  - [PB, NS, PM]
  - [PB, Z, PB]
  - [PB, PS, PB]
  - [PB, PB, PB]
and: min
implication: min
aggregation: max
defuzzifier: centroid
resolution: 200
out_of_range: clamp       # a larger error still means "big", never "no rule fires"
law:
  gain: 0.03              # rad/s of correction per step at out = 1: 3 rad/s^2 at 100 Hz
  limits: [-1.0, 1.0]     # the correction never exceeds half the top wheel speed
