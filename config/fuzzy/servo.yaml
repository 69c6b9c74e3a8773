# The chapter's servo fuzzy controller (tutorial2_controller's FuzzyServer, designed in QtFuzzyLite):
# inputs e (angle error) and ce (change of error per control step), output out (angle increment, scaled
# by law.gain = 1/90 and accumulated into the servo's target angle). Format: tutorial_controller/fuzzy/definition.py.
name: servo
description: Position fuzzy controller of the chapter's servo (Table 1 rules, Fig. 15 memberships)
inputs:
  - name: e
    range: [-7, 7]
    terms:
      N: [trapezoid, -7, -7, -1.75, 0]
      Z: [triangle, -1.75, 0, 1.75]
      P: [trapezoid, 0, 1.75, 7, 7]
  - name: ce
    range: [-7, 7]
    terms:
      N: [trapezoid, -7, -7, -1.75, 0]
      Z: [triangle, -1.75, 0, 1.75]
      P: [trapezoid, 0, 1.75, 7, 7]
output:
  name: out
  range: [-3.5, 3.5]
  default: 0
  terms:
    NB: [triangle, -3.5, -3.5, -1.75]
    NS: [triangle, -3.5, -1.75, 0]
    Z: [triangle, -1.75, 0, 1.75]
    PS: [triangle, 0, 1.75, 3.5]
    PB: [triangle, 1.75, 3.5, 3.5]
rules:       # [e, ce, out]: the chapter's Table 1
  - [N, N, NB]
  - [N, Z, NS]
  - [N, P, Z]
  - [Z, N, NS]
  - [Z, Z, Z]
  - [Z, P, PS]
  - [P, N, Z]
  - [P, Z, PS]
  - [P, P, PB]
and: min
implication: min
aggregation: max
defuzzifier: centroid
resolution: 200
out_of_range: zero
law:
  gain: 0.011111111111111112          # 1/90, the original's scaling of out
  limits: [-3.141592653589793, 3.141592653589793]
