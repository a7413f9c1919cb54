"""python-control interop: a derived model as ``control.TransferFunction`` /
``control.StateSpace`` (install the extra ``symsusp[control]``).

Both take one parameter point (scalars). Transfer functions run from the road
displacement y (m) or the controlled damper force u (N) to a response; the state-space
system has the inputs (y, ẏ, ÿ, u) of :meth:`symsusp.models.Model.state_space` and one
output per response — driven with a consistent (y, ẏ, ÿ) it reproduces the transfer
functions.
"""

from __future__ import annotations

import numpy as np

from symsusp.core.errors import InputError


def _control():
    try:
        import control
    except ImportError:
        raise InputError("python-control is not installed: pip install 'symsusp[control]'") \
            from None
    return control


def _scalar(params):
    for name, value in params.items():
        if np.ndim(value) != 0:
            raise InputError(parameter=name, value=np.shape(value),
                             detail="must be a scalar for a python-control system (one "
                                    "parameter point)")


def transfer_function(model, response, source="road", **params):
    """``control.TransferFunction`` from ``source`` ("road": y, or "force": u) to
    ``response``, for one parameter point (SI units)."""
    control = _control()
    _scalar(params)
    if source == "road":
        num, den = model.transfer(response, **params)
    elif source == "force":
        num, den = model.control_transfer(response, **params)
    else:
        raise InputError(parameter="source", value=source, detail="is not one of road, force")
    num, den = np.trim_zeros(np.asarray(num, float)[::-1], "f"), np.asarray(den, float)[::-1]
    return control.TransferFunction(num if num.size else [0.0], den,
                                    inputs=["y" if source == "road" else "u"],
                                    outputs=[response], name=f"{model.name}:{response}")


def state_space(model, **params):
    """``control.StateSpace`` with inputs (y, ẏ, ÿ[, u]) and every response as an output."""
    control = _control()
    _scalar(params)
    ss = model.state_space(**params)
    names = list(model.responses)
    C = np.stack([ss.C[name] for name in names])
    D = np.stack([ss.D[name] for name in names])
    states = [f"x_{node}" for node in model.nodes] + [f"v_{node}" for node in model.nodes]
    return control.StateSpace(ss.A, ss.B, C, D, inputs=list(ss.inputs), outputs=names,
                              states=states, name=model.name)


__all__ = ["state_space", "transfer_function"]
