"""Python source of an expression tree, for the engine's generated code (``ast.unparse`` is Python 3.9's; Noetic
runs 3.8). Every operation is parenthesized, so the source means exactly what the tree does; a non-finite
float constant is written as an expression that makes it (``inf`` and ``nan`` are no literals)."""
import ast
import math

_BINARY = {ast.Add: '+', ast.Sub: '-', ast.Mult: '*', ast.Div: '/', ast.FloorDiv: '//', ast.Mod: '%', ast.Pow: '**'}
_UNARY = {ast.USub: '-', ast.UAdd: '+', ast.Not: 'not '}
_COMPARE = {ast.Lt: '<', ast.LtE: '<=', ast.Gt: '>', ast.GtE: '>=', ast.Eq: '==', ast.NotEq: '!=', ast.Is: 'is',
            ast.IsNot: 'is not', ast.In: 'in', ast.NotIn: 'not in'}
_BOOLEAN = {ast.And: ' and ', ast.Or: ' or '}


def _constant(value):
    if isinstance(value, float) and not math.isfinite(value):
        if math.isnan(value):
            return '(1e309-1e309)'
        return '1e309' if value > 0 else '(-1e309)'
    return '(%r)' % (value,) if isinstance(value, (int, float)) and not isinstance(value, bool) else repr(value)


def unparse(node):
    """The source of ``node`` (an expression: ``ast.Expression`` or one of its nodes)."""
    if isinstance(node, ast.Expression):
        return unparse(node.body)
    if isinstance(node, ast.Constant):
        return _constant(node.value)
    if isinstance(node, ast.Name):
        return node.id
    if isinstance(node, ast.Attribute):
        return '%s.%s' % (unparse(node.value), node.attr)
    if isinstance(node, ast.BinOp):
        return '(%s %s %s)' % (unparse(node.left), _BINARY[type(node.op)], unparse(node.right))
    if isinstance(node, ast.UnaryOp):
        return '(%s%s)' % (_UNARY[type(node.op)], unparse(node.operand))
    if isinstance(node, ast.BoolOp):
        return '(%s)' % _BOOLEAN[type(node.op)].join(unparse(value) for value in node.values)
    if isinstance(node, ast.Compare):
        parts = [unparse(node.left)]
        for op, right in zip(node.ops, node.comparators):
            parts += [_COMPARE[type(op)], unparse(right)]
        return '(%s)' % ' '.join(parts)
    if isinstance(node, ast.IfExp):
        return '(%s if %s else %s)' % (unparse(node.body), unparse(node.test), unparse(node.orelse))
    if isinstance(node, ast.Call) and not node.keywords:
        return '%s(%s)' % (unparse(node.func), ', '.join(unparse(arg) for arg in node.args))
    if isinstance(node, ast.Tuple):
        return '(%s)' % ''.join(unparse(item) + ', ' for item in node.elts)
    if isinstance(node, ast.Subscript):
        index = node.slice.value if type(node.slice).__name__ == 'Index' else node.slice   # 3.8 wraps it
        return '%s[%s]' % (unparse(node.value), unparse(index))
    raise ValueError('no source for %s' % type(node).__name__)
