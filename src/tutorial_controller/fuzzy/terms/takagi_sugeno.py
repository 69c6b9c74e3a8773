"""fuzzylite's terms that compute a value rather than a shape: Constant, Linear (of the inputs) and Function
(a formula of the engine's variables), the consequents of Takagi-Sugeno engines (pure, no rospy)."""
from tutorial_controller.fuzzy.function import Formula
from tutorial_controller.fuzzy.terms.base import Term


class Constant(Term):
    arity = 1
    PARAMETERS = ('a',)
    EXPRESSION = 'a'

    def fll_parameters(self):
        return repr(float(self.params[0]))


class Linear(Term):
    """c1*input1 + ... + cn*inputn (+ c0 when one more coefficient than inputs)."""

    static = False

    def membership(self, x):
        raise TypeError('Linear term %r reads the engine: use value(x, state)' % self.name)

    def value(self, x, state):
        inputs = state[0]
        coefficients = self.params
        result = 0.0
        for coefficient, value in zip(coefficients, inputs):
            result += coefficient * value
        if len(coefficients) > len(inputs):
            result += coefficients[-1]
        return result

    def fll_parameters(self):
        return ' '.join(repr(float(v)) for v in self.params)


class Function(Term):
    """A formula of x and the engine's variables (``function.Formula``)."""

    static = False

    def __init__(self, name, formula, variable_names):
        self.name, self.params, self.height = name, (), 1.0
        self.formula = Formula(formula, set(variable_names) | {'x'})
        self._evaluate = self.formula.fast

    def make_ieee(self):
        self._evaluate = self.formula.ieee

    def inline_value(self, x, values, constant):
        """value(x, state) as an expression (``function.Formula.inline``): ``values`` names state[1]."""
        return self.formula.inline(x, values, constant)

    def membership(self, x):
        raise TypeError('Function term %r reads the engine: use value(x, state)' % self.name)

    def value(self, x, state):
        variables = state[1]   # the engine's {name: value}; x set last, as fuzzylite sets it
        variables['x'] = x
        return self._evaluate(variables)

    def fll_parameters(self):
        return self.formula.text
