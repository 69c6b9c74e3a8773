"""A definition the compiled fast path takes, built as scikit-fuzzy objects (benches and tests compare
against scikit-fuzzy; the runtime never imports it).

``build_skfuzzy(definition)`` -> (ControlSystem, [Antecedent], Consequent). Universes are the range
sampled at ``resolution + 1`` points plus every vertex, so scikit-fuzzy's interpolated memberships are
exact at the breakpoints. scikit-fuzzy clamps inputs to the universe: compare in clamp mode. Use one
ControlSystemSimulation per thread (a simulation keeps per-instance state).
"""
from tutorial_controller.fuzzy.compiled import rule_table


def build_skfuzzy(definition):
    table = rule_table(definition.engine)
    if table is None:
        raise ValueError('%s: scikit-fuzzy cannot express this definition (beyond the fast path)' % definition.name)
    import numpy as np
    import skfuzzy as fuzz
    from skfuzzy import control as ctrl
    engine = definition.engine
    output = engine.outputs[0]
    resolution = output.defuzzifier[1]

    def trapezoid(term):
        return [term.a, term.b, term.b, term.c] if term.kind == 'Triangle' else [term.a, term.b, term.c, term.d]

    def universe(variable):
        points = np.linspace(variable.low, variable.high, resolution + 1)
        vertices = [v for term in variable.terms.values() for v in trapezoid(term)]
        return np.unique(np.concatenate([points, vertices]))

    def add_terms(fuzzy_variable, variable):
        for name, term in variable.terms.items():
            fuzzy_variable[name] = term.height * fuzz.trapmf(fuzzy_variable.universe, trapezoid(term))

    antecedents = []
    for variable in engine.inputs:
        antecedent = ctrl.Antecedent(universe(variable), variable.name)
        add_terms(antecedent, variable)
        antecedents.append(antecedent)
    consequent = ctrl.Consequent(universe(output), output.name, defuzzify_method='centroid')
    add_terms(consequent, output)
    and_func = np.fmin if engine.blocks[0].conjunction == 'Minimum' else np.multiply
    rules = []
    for row, consequents in table.items():
        condition = None
        for antecedent, variable, index in zip(antecedents, engine.inputs, row):
            term = antecedent[variable.term_names[index]]
            condition = term if condition is None else condition & term
        for index in consequents:
            rules.append(ctrl.Rule(condition, consequent[output.term_names[index]], and_func=and_func))
    return ctrl.ControlSystem(rules), antecedents, consequent
