"""symsusp.codegen.printer: the deterministic line wrapping of generated source."""

from __future__ import annotations

import ast

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from symsusp.codegen.printer import KernelPrinter, wrap_expression

NAMES = sympy.symbols("sprung_mass electrical_damping inherent_damping road_roughness x")
FUNCS = (sympy.sqrt, sympy.exp, sympy.atan, lambda e: e**3, lambda e: 1 / e)


@st.composite
def expressions(draw, depth=4):
    """Random SymPy expressions: sums, products and quotients of symbols and functions."""
    if depth == 0 or draw(st.booleans()):
        base = draw(st.sampled_from(NAMES))
        return base * draw(st.integers(1, 40)) if draw(st.booleans()) else base
    kind = draw(st.sampled_from(("add", "mul", "div", "func")))
    left, right = draw(expressions(depth - 1)), draw(expressions(depth - 1))
    if kind == "add":
        return left + right - draw(st.sampled_from(NAMES))
    if kind == "mul":
        return left * right
    if kind == "div":
        return left / (right + 1)
    return draw(st.sampled_from(FUNCS))(left + right)


def _same_code(a: str, b: str) -> bool:
    return ast.dump(ast.parse(a)) == ast.dump(ast.parse(b))


@settings(max_examples=60, deadline=None)
@given(expr=expressions(), width=st.sampled_from([40, 60, 100]))
def test_wrapped_assignment_is_the_same_code_and_fits(expr, width):
    rhs = KernelPrinter().doprint(expr)
    lines = wrap_expression("    _x0 = ", rhs, width=width)
    assert _same_code("_x0 = " + rhs, "\n".join(lines).strip())
    # a line may only be longer when it is one token that cannot be broken
    assert all(len(line) <= width or len(line.split()) == 1 for line in lines), lines
    assert lines == wrap_expression("    _x0 = ", rhs, width=width)      # deterministic


@pytest.mark.parametrize("prefix, expr, suffix, first", [
    ("    _shape = ", "numpy.broadcast_shapes(" + ", ".join(f"argument_{i}.shape"
                                                     for i in range(12)) + ")", "",
     "    _shape = numpy.broadcast_shapes(argument_0"),    # a call keeps its brackets
    ("k.arg_names = ", "(" + ", ".join(f'"argument_{i}"' for i in range(12)) + ",)", "",
     'k.arg_names = ("argument_0"'),                        # so does a tuple
    ("    y = ", " + ".join(f"numpy.sqrt(argument_{i})" for i in range(12)), "",
     "    y = (numpy.sqrt("),                                 # a sum is put in parentheses
    ("    return _out(", " + ".join(f"numpy.sqrt(argument_{i})" for i in range(12)),
     ", _shape, float)", "    return _out(numpy.sqrt("),    # not inside a call's brackets
    ("    return Result(*evaluate(", "_long_kernel_name_block, _args, float, 5", "))",
     "    return Result(*evaluate(_long_kernel_name_block,"),  # arguments stay arguments
])
def test_calls_and_tuples_break_inside_their_own_brackets(prefix, expr, suffix, first):
    lines = wrap_expression(prefix, expr, suffix, width=80 if "Result" not in prefix else 56)
    assert len(lines) > 1 and all(len(line) <= 80 for line in lines), lines
    assert _same_code(prefix.strip() + expr + suffix, "\n".join(lines).strip())
    assert lines[0].startswith(first)


def test_breaks_prefer_plus_and_minus_and_never_split_dotted_names():
    expr = " + ".join(f"numpy.sqrt(long_argument_name_{i})*numpy.pi" for i in range(8))
    lines = wrap_expression("    y = ", expr, width=72)
    assert all(line.lstrip().startswith(("y = (", "+ ")) for line in lines)
    assert not any(line.rstrip().endswith(("numpy", ".")) for line in lines)


def test_long_call_head_gets_a_hanging_indent():
    prefix = "    return ComfortPowerBivariateCoefficientsResult(*evaluate("
    lines = wrap_expression(prefix, "_comfort_power_bivariate_coefficients_block, _args, "
                            "float, 48", "))")
    assert lines == [prefix, "        _comfort_power_bivariate_coefficients_block, _args, "
                             "float, 48))"]


def test_short_statement_is_left_alone():
    assert wrap_expression("    y = ", "a + b") == ["    y = a + b"]
