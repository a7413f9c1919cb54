"""Symbols shared by every derivation: the rig parameters of thesis Table 2.1.

Each parameter is a SymPy symbol with its thesis name (used in LaTeX) and an
:class:`~symsusp.codegen.Arg` with its spelled-out Python name (used in generated code
and in rig files), its SI unit, and the range the tests sample it from.

Proof steps of a derivation (an identity SymPy must confirm, a degree, a sign) are
checked with :func:`require`, which raises :class:`DerivationError`; ``assert`` is not
used because ``python -O`` strips it.
"""

from __future__ import annotations

import inspect
import linecache
from pathlib import Path

import sympy

from symsusp.codegen import Arg

_pos = {"positive": True, "real": True}

# Mechanical side
m = sympy.Symbol("m", **_pos)
k = sympy.Symbol("k", **_pos)
c_f = sympy.Symbol("c_f", **_pos)
# DC machine
J_m = sympy.Symbol("J_m", **_pos)
k_t = sympy.Symbol("k_t", **_pos)
k_e = sympy.Symbol("k_e", **_pos)
R_int = sympy.Symbol("R_int", **_pos)
R_load = sympy.Symbol("R_load", **_pos)
# Gearhead
J_g = sympy.Symbol("J_g", **_pos)
k_g = sympy.Symbol("k_g", **_pos)
eta_g = sympy.Symbol("eta_g", **_pos)
# Ball screw
J_b = sympy.Symbol("J_b", **_pos)
lead = sympy.Symbol("l", **_pos)
eta_b = sympy.Symbol("eta_b", **_pos)
# Derived quantities used as kernel inputs downstream
c = sympy.Symbol("c", **_pos)            # electrical damping coefficient
m_i = sympy.Symbol("m'", **_pos)         # inertance
m_eq = sympy.Symbol("m_eq", **_pos)      # equivalent mass
c_eq = sympy.Symbol("c_eq", **_pos)      # total damping c_f + c
c_h = sympy.Symbol("c_h", **_pos)        # harvesting coefficient: P = c_h * zdot**2
omega = sympy.Symbol("omega", **_pos)    # angular frequency

ARG = {
    "sprung_mass": Arg(m, "sprung mass m, kg", (5.0, 60.0), "sprung_mass"),
    "spring_constant": Arg(k, "spring constant k, N/m", (5e3, 1e5), "spring_constant"),
    "inherent_damping": Arg(c_f, "inherent viscous damping c_f, N·s/m", (10.0, 500.0),
                            "inherent_damping"),
    "motor_inertia": Arg(J_m, "rotor inertia of the DC motor J_m, kg·m²", (1e-6, 1e-4),
                         "motor_inertia"),
    "torque_constant": Arg(k_t, "torque constant k_t, N·m/A", (0.05, 0.5), "torque_constant"),
    "back_emf_constant": Arg(k_e, "back-EMF coefficient k_e, V·s/rad", (0.05, 0.5),
                             "back_emf_constant"),
    "internal_resistance": Arg(R_int, "internal resistance of the DC motor R_int, Ω",
                               (1.0, 30.0), "internal_resistance"),
    "load_resistance": Arg(R_load, "load resistance R_load, Ω", (1.0, 1000.0),
                           "load_resistance"),
    "gearhead_inertia": Arg(J_g, "rotor inertia of the gearhead J_g, kg·m²", (1e-7, 1e-5),
                            "gearhead_inertia"),
    "gear_ratio": Arg(k_g, "gear ratio of the gearhead k_g, 1", (2.0, 50.0), "gear_ratio"),
    "gearhead_efficiency": Arg(eta_g, "efficiency of the gearhead η_g, 1", (0.5, 1.0),
                               "gearhead_efficiency"),
    "screw_inertia": Arg(J_b, "rotor inertia of the ball screw J_b, kg·m²", (1e-5, 1e-3),
                         "screw_inertia"),
    "screw_lead": Arg(lead, "lead of the ball screw l, m/rev", (0.01, 0.1), "screw_lead"),
    "screw_efficiency": Arg(eta_b, "efficiency of the ball screw η_b, 1", (0.5, 1.0),
                            "screw_efficiency"),
    "electrical_damping": Arg(c, "electrical damping coefficient c, N·s/m", (10.0, 3000.0),
                              "electrical_damping"),
    "inertance": Arg(m_i, "inertance of the damper m', kg", (1.0, 40.0), "inertance"),
    "equivalent_mass": Arg(m_eq, "equivalent mass m_eq = m + m', kg", (10.0, 100.0),
                           "equivalent_mass"),
    "total_damping": Arg(c_eq, "total damping c_eq = c_f + c, N·s/m", (50.0, 3000.0),
                         "total_damping"),
    "harvesting_coefficient": Arg(c_h, "harvesting coefficient c_h (P = c_h·ż²), N·s/m",
                                  (10.0, 2000.0), "harvesting_coefficient"),
    "omega": Arg(omega, "angular frequency ω, rad/s", (1.0, 100.0), "omega"),
}


def args(*names: str) -> tuple[Arg, ...]:
    """The :class:`Arg` objects for the named parameters, in the given order."""
    return tuple(ARG[n] for n in names)


MOTOR_CHAIN = ("back_emf_constant", "torque_constant", "internal_resistance", "gear_ratio",
               "gearhead_efficiency", "screw_lead", "screw_efficiency")
"""The parameters that set the electrical damping c(R_load), in kernel argument order."""


class DerivationError(RuntimeError):
    """A proof step of a derivation does not hold: generated/ would be wrong."""


def require(condition, what: str = "", *, detail=None) -> None:
    """Raise :class:`DerivationError` unless ``condition`` is true (a derivation's proof step).

    Parameters
    ----------
    condition : bool or sympy Boolean
        The step, e.g. ``sympy.simplify(lhs - rhs) == 0``.
    what : str, optional
        What the step establishes; by default the source line of the call.
    detail : object, optional
        Values shown in the message (the objects involved).

    Raises
    ------
    DerivationError
        ``derivations/<module>.py:<line> (<function>): proof step failed: <what>``.
    """
    if condition:
        return
    caller = inspect.currentframe().f_back
    code = caller.f_code
    if not what:
        what = linecache.getline(code.co_filename, caller.f_lineno).strip()
    message = (f"derivations/{Path(code.co_filename).name}:{caller.f_lineno} "
               f"({code.co_name}): proof step failed: {what}")
    if detail is not None:
        message += f"; detail: {detail!r}"
    raise DerivationError(message)
