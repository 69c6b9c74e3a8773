"""fuzzylite 6.0's hedges (pure, no rospy). ``any`` is a proposition of its own ("x is any" is 1
whatever x): the evaluator handles it. Square roots follow C (NaN below 0), so a degree outside [0, 1]
gives what fuzzylite gives.
"""
from tutorial_controller.fuzzy.numeric import c_sqrt, is_le


def _seldom(x):
    return c_sqrt(0.5 * x) if is_le(x, 0.5) else 1.0 - c_sqrt(0.5 * (1.0 - x))


def _extremely(x):
    return 2.0 * x * x if is_le(x, 0.5) else 1.0 - 2.0 * (1.0 - x) * (1.0 - x)


HEDGES = {
    'not': lambda x: 1.0 - x,
    'very': lambda x: x * x,
    'somewhat': c_sqrt,
    'seldom': _seldom,
    'extremely': _extremely,
    'any': lambda x: 1.0,
}
