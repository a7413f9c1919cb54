"""``symsusp damper``: electrical damping and equivalent parameters for a load resistance."""

from __future__ import annotations

import math

from symsusp.cli import DIMENSIONLESS, check, common_options, flag_aliases, number, table_rows
from symsusp.core import limits
from symsusp.core.output import emit
from symsusp.core.rig import load_rig


def register(commands, optimize, chart):
    p = commands.add_parser("damper", help="damping, inertance and damping ratio for a load "
                            "resistance (thesis Ch. 2, Table 2.2)")
    p.add_argument("--R-load", dest="R_load", type=number, required=True, metavar="OHM",
                   help="load resistance R_load, Ω (0 to 1e9)")
    common_options(p)
    flag_aliases(p, load_resistance="R_load")
    p.set_defaults(func=run)


def damper_summary(rig, load_resistance: float) -> dict:
    """The damper contract: c, c_eq, zeta_eq, m_eq, inertance, c_max (SI units)."""
    c = float(rig.electrical_damping(load_resistance))
    eq = rig.equivalent(c)
    return {
        "R_load": float(load_resistance),
        "c": c,
        "c_eq": float(eq.total_damping),
        "zeta_eq": float(eq.damping_ratio),
        "m_eq": float(eq.equivalent_mass),
        "inertance": rig.inertance,
        "c_max": rig.maximum_damping,
        "f_n": float(eq.natural_frequency) / (2 * math.pi),
    }


def run(args):
    check("--R-load", args.R_load, limits.LOAD_RESISTANCE)
    rig = load_rig(args.rig)
    result = damper_summary(rig, args.R_load)
    emit(result, args.json, table_rows(result, LABELS))


LABELS = {"R_load": ("load resistance R_load", "Ω"),
          "c": ("electrical damping c", "N·s/m"),
          "c_eq": ("total damping c_eq = c_f + c", "N·s/m"),
          "zeta_eq": ("damping ratio ζ_eq", DIMENSIONLESS),
          "m_eq": ("equivalent mass m_eq", "kg"),
          "inertance": ("inertance of the damper", "kg"),
          "c_max": ("largest electrical damping c_max (R_load = 0)", "N·s/m"),
          "f_n": ("natural frequency f_n", "Hz")}
"""Table labels and units of :func:`damper_summary`'s keys."""
