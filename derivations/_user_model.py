"""Model files (:mod:`symsusp.models.spec`) as :class:`~derivations.models.base.LinearModel`:
the same engine (:func:`derivations.linear.derive_model`) and templates as the shipped
models, so a user's model gets the same kernels.

The regenerative damper takes the shipped symbols c, m' and c_f (their names and ranges
come from :mod:`derivations.common`), so the machine record (rig file) supplies them as it
does for the shipped models. The damper's stroke and stroke velocity are the declared
responses of its node pair where the file has them, else responses ``damper_stroke`` and
``damper_stroke_velocity`` are added.
"""

from __future__ import annotations

from pathlib import Path

import sympy

from derivations.common import ARG, c, c_f, m_i
from derivations.models.base import (ControlForce, Damper, Inerter, LinearModel, Mass,
                                     RegenerativeDamper, Response, Spring, s)
from symsusp.codegen import Arg
from symsusp.models.spec import ModelSpec

_ELEMENTS = {"spring": Spring, "damper": Damper, "inerter": Inerter}
_ORDER = {"displacement": 0, "velocity": 1, "acceleration": 2}


def linear_model(spec: ModelSpec) -> LinearModel:
    """The :class:`LinearModel` of a checked model file."""
    symbols = {name: sympy.Symbol(name, positive=True, real=True) for name in spec.parameters}
    args = [Arg(symbols[name], f"{name}, {p.unit}", tuple(p.range), name)
            for name, p in spec.parameters.items()]
    elements = []
    for e in spec.elements:
        if e.type == "mass":
            elements.append(Mass(e.nodes[0], symbols[e.value]))
        elif e.type == "regenerative_damper":
            elements.append(RegenerativeDamper(*e.nodes, electrical_damping=c, inertance=m_i,
                                               inherent_damping=c_f))
        else:
            elements.append(_ELEMENTS[e.type](*e.nodes, symbols[e.value]))
    damper = next((el for el in elements if isinstance(el, RegenerativeDamper)), None)
    if damper is not None:
        args += [ARG["inherent_damping"], ARG["electrical_damping"], ARG["inertance"]]
    draft = LinearModel(spec.name, spec.title, spec.nodes, tuple(elements), tuple(args), (),
                        None, None, None)
    responses = []
    for r in spec.responses:
        where = draft.displacement(r.of[0])
        if len(r.of) == 2:
            where -= draft.displacement(r.of[1])
        responses.append(Response(r.name, s**_ORDER[r.kind] * where, r.doc, r.unit))
    stroke = stroke_velocity = None
    if damper is not None:
        elements.append(ControlForce(damper.a, damper.b, "damper_force_command"))
        pair = (damper.a, damper.b)
        for r in spec.responses:
            if r.of == pair and r.kind == "displacement" and stroke is None:
                stroke = r.name
            if r.of == pair and r.kind == "velocity" and stroke_velocity is None:
                stroke_velocity = r.name
        z = draft.displacement(damper.a) - draft.displacement(damper.b)
        if stroke is None:
            stroke = "damper_stroke"
            responses.append(Response(stroke, z, f"damper stroke z = x_{damper.a} − "
                                      f"x_{damper.b}", "m"))
        if stroke_velocity is None:
            stroke_velocity = "damper_stroke_velocity"
            responses.append(Response(stroke_velocity, s * z, "damper stroke velocity ż", "m/s"))
    return LinearModel(spec.name, spec.title, spec.nodes, tuple(elements), tuple(args),
                       tuple(responses), damper, stroke_velocity, stroke,
                       notes=f"From the model file {Path(spec.source).name}.")


def derive(spec: ModelSpec, outdir: Path) -> list[Path]:
    """Derive the model file's kernels and write them into ``outdir``: transfer functions,
    state space, no closed-form design tables or power polynomial (they take minutes for a
    3-mass model; the run time's general path computes the same numbers)."""
    from sympy.core import random as sympy_random

    from derivations import linear
    from symsusp.codegen import write_module
    sympy_random.seed(20261214)
    module = linear.derive_model(linear_model(spec), design=False, power=False,
                                 source=f"the model file {Path(spec.source).name} "
                                        f"(SHA-256 {spec.digest[:16]}…)")
    return write_module(module, Path(outdir))


def main(argv) -> int:
    """``python -c 'from derivations._user_model import main' FILE OUTDIR``: derive a model
    file into OUTDIR (what :func:`symsusp.models.user.derive` runs in a fresh interpreter);
    a bad file or a singular model is one line on stderr and exit status 2."""
    import sys

    from derivations.models.base import ModelError
    from symsusp.core.errors import InputError
    from symsusp.models import spec as model_spec
    path, outdir = argv
    try:
        derive(model_spec.read(path), Path(outdir))
    except (InputError, ModelError) as exc:
        print(f"model file {path!r}: {exc}" if isinstance(exc, ModelError) else exc,
              file=sys.stderr)
        return 2
    return 0
