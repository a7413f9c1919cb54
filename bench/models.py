"""Model-engine benchmarks: the quarter car's closed forms and power optimum at 10⁶ points.

* ``quarter_car_closed_form_1e6``: the quarter car's metrics on a 1000 × 1000 (k, c)
  design grid on the City road (point contact) with
  :func:`symsusp.stochastic.quarter_car.design_metrics` (the model's factored closed forms,
  checks included), against a per-point loop
  of adaptive ``scipy.integrate.quad`` of the two spectral densities. The reference is
  ``mpmath.quad`` (30 digits, of the double-precision density) on random grid points;
  quad's ``epsrel`` is the loosest of a
  ladder whose worst error there is ≤ the engine's (equal accuracy).
* ``quarter_car_c_opt_1e6``: :meth:`symsusp.models.Model.power_optimal_damping` for 10⁶
  random vehicles (m_s, m_u, k, k_t, c_f) against a per-point bounded
  ``scipy.optimize.minimize_scalar`` of E_P (``xatol`` 1e-8 c_max).

Both baselines are timed on a subsample and reported per point.
"""

from __future__ import annotations

import math
import time
import warnings

import mpmath
import numpy as np
from scipy.integrate import IntegrationWarning, quad
from scipy.optimize import minimize_scalar

from symsusp.models import get_model
from symsusp.roads.iso8608 import REFERENCE_SPATIAL_FREQUENCY, THESIS_WEIGHTING
from symsusp.stochastic import quarter_car as qc
from symsusp.stochastic.analysis import Road

N_SIDE = 1000
SUBSAMPLE = 12
QUAD_LADDER = (1e-6, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13)
MODEL = get_model("quarter-car")


def _densities(p, road):
    """The spectral densities of E[a²] (thesis weighting) and E[ż²] per rad/s, one-sided,
    as plain Python functions of ω (for quad and mpmath)."""
    g = 2 * math.pi * road.roughness * REFERENCE_SPATIAL_FREQUENCY**2 * road.speed
    na, da = MODEL.transfer("body_acceleration", **p)
    nv, dv = MODEL.transfer("stroke_velocity", **p)
    (wn, wd) = THESIS_WEIGHTING
    na, da, nv, dv = (list(map(float, np.ravel(x))) for x in (na, da, nv, dv))

    def poly(c, s):
        return sum(ci * s**i for i, ci in enumerate(c))

    def accel(w):
        s = 1j * w
        return g * abs(poly(na, s) / poly(da, s) * poly(wn, s) / poly(wd, s) / s) ** 2

    def stroke_velocity(w):
        s = 1j * w
        return g * abs(poly(nv, s) / poly(dv, s) / s) ** 2

    return accel, stroke_velocity


REPEATS = 5


def _timed(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def _quad(f, epsrel):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IntegrationWarning)
        return quad(f, 0.0, math.inf, epsabs=0.0, epsrel=epsrel, limit=500)[0]


def _mp(f):
    """mpmath's tanh-sinh quadrature (30 digits) of the double-precision density: the
    reference is limited by the density's rounding (≈ 1e-15), far below the errors
    compared here."""
    mpmath.mp.dps = 30
    return float(mpmath.quad(lambda w: f(float(w)), [0, 10, 100, 1000, mpmath.inf]))


def closed_form_entry(car, road) -> dict:
    ks = np.geomspace(car.spring_constant_low, car.spring_constant_high, N_SIDE)[:, None]
    # up to 0.999 c_max: at c_max itself E_P is exactly 0 (R_load = 0), where a relative
    # error means nothing
    cs = np.linspace(50.0, 0.999 * car.maximum_damping, N_SIDE)[None, :]
    p = qc.vehicle_parameters(car)
    p.update(spring_constant=ks, electrical_damping=cs)
    c_h = car.call(qc._damper.harvesting_coefficient, electrical_damping=cs)
    fields = ("rms_body_acceleration", "E_P")    # what the baseline integrates
    result = qc.design_metrics(car, road, ks, cs, fields=fields)   # warm-up, out= target

    def engine():
        return qc.design_metrics(car, road, ks, cs, out=result, fields=fields)

    t_engine = min(_timed(engine) for _ in range(REPEATS)) / ks.size / cs.size
    t_alloc = min(_timed(lambda: qc.design_metrics(car, road, ks, cs, fields=fields))
                  for _ in range(REPEATS)) / ks.size / cs.size
    t_all = min(_timed(lambda: qc.design_metrics(car, road, ks, cs))
                for _ in range(REPEATS)) / ks.size / cs.size
    e_a2, e_p = result.rms_body_acceleration**2, result.E_P
    rng = np.random.default_rng(5)
    points = [(int(i), int(j)) for i, j in zip(rng.integers(0, N_SIDE, SUBSAMPLE),
                                                rng.integers(0, N_SIDE, SUBSAMPLE))]
    dens = []
    ref, worst_cf = [], 0.0
    for i, j in points:
        q = dict(p, spring_constant=float(ks[i, 0]), electrical_damping=float(cs[0, j]))
        fa, fv = _densities(q, road)
        chj = float(np.ravel(c_h)[j])
        dens.append((fa, fv, chj))
        ra, rv = _mp(fa), _mp(fv)
        ref.append((ra, rv))
        worst_cf = max(worst_cf, abs(e_a2[i, j] / ra - 1), abs(e_p[i, j] / (chj * rv) - 1))
    chosen, worst_quad = QUAD_LADDER[-1], math.inf
    for epsrel in QUAD_LADDER:
        worst = max(max(abs(_quad(fa, epsrel) / ra - 1), abs(_quad(fv, epsrel) / rv - 1))
                    for (fa, fv, _), (ra, rv) in zip(dens, ref))
        if worst <= worst_cf:
            chosen, worst_quad = epsrel, worst
            break
        worst_quad = worst
    t0 = time.perf_counter()
    for fa, fv, chj in dens:
        _quad(fa, chosen), chj * _quad(fv, chosen)
    t_quad = (time.perf_counter() - t0) / len(dens)
    return {"ratio": t_quad / t_engine, "ns_per_point": t_engine * 1e9,
            "symsusp": "design_metrics(car, road, ks, cs, out=result, fields=(RMS body "
                       "acceleration (thesis weighting), E_P)): the two closed forms the "
                       "baseline integrates, from the factored forms, checks on, into "
                       "preallocated result arrays; best of 5",
            "allocating_ns_per_point": t_alloc * 1e9,
            "all_seven_metrics_ns_per_point": t_all * 1e9,
            "ratio_all_seven_metrics": t_quad / t_all,
            "ratio_allocating": t_quad / t_alloc,
            "baseline": f"per-point scipy quad of both densities, epsrel {chosen:g}",
            "baseline_us_per_point": t_quad * 1e6, "engine_worst_error": worst_cf,
            "quad_worst_error": worst_quad, "points": int(ks.size * cs.size),
            "target": 1e5}


def c_opt_entry(car, road) -> dict:
    rng = np.random.default_rng(9)
    n = N_SIDE * N_SIDE
    p = qc.vehicle_parameters(car)
    p.update(sprung_mass=rng.uniform(200, 600, n), unsprung_mass=rng.uniform(20, 70, n),
             spring_constant=rng.uniform(1.2e4, 5e4, n), tyre_stiffness=rng.uniform(1.5e5, 3e5, n),
             inherent_damping=rng.uniform(20, 500, n))
    p.pop("electrical_damping")
    c_max = car.maximum_damping
    c_opt = MODEL.power_optimal_damping(road, c_max, **p)
    t_engine = min(_timed(lambda: MODEL.power_optimal_damping(road, c_max, **p))
                   for _ in range(REPEATS)) / n
    # the general path (stationarity polynomial, real roots), as taken with tyre damping
    general = {key: (v[:20_000] if np.ndim(v) else v) for key, v in p.items()}
    general["tyre_damping"] = rng.uniform(50.0, 500.0, 20_000)
    t_general = min(_timed(lambda: MODEL.power_optimal_damping(road, c_max, **general))
                    for _ in range(2)) / 20_000
    idx = rng.integers(0, n, SUBSAMPLE)
    t0 = time.perf_counter()
    worst = 0.0
    for i in idx:
        q = {key: (float(v[i]) if np.ndim(v) else v) for key, v in p.items()}

        def negative(c):
            e = MODEL.variance("stroke_velocity", road, electrical_damping=c, **q)
            return -float(c * (1 - c / c_max) * e)

        res = minimize_scalar(negative, bounds=(1e-9 * c_max, c_max), method="bounded",
                              options={"xatol": 1e-8 * c_max})
        worst = max(worst, abs(res.x - c_opt[i]) / c_max)
    t_base = (time.perf_counter() - t0) / len(idx)
    return {"ratio": t_base / t_engine, "ns_per_point": t_engine * 1e9,
            "symsusp": "Model.power_optimal_damping: with c_t = 0 (the example car) the "
                       "derived closed form c_opt = √(c_f (c_f + c_max)) − c_f per vehicle; "
                       "best of 5",
            "general_path_ns_per_point": t_general * 1e9,
            "ratio_general_path": t_base / t_general,
            "general_path": "the same call for 2·10⁴ vehicles with tyre damping c_t in "
                            "50-500 N·s/m (stationarity polynomial and its real roots)",
            "baseline": "per-point bounded minimize_scalar of E_P (xatol 1e-8 c_max)",
            "baseline_us_per_point": t_base * 1e6, "worst_c_difference_over_c_max": worst,
            "points": n, "target": 1e4}


def run(quiet: bool = False) -> dict:
    car = qc.example_car()
    road = Road.from_class("C", 50 / 3.6, footprint=0.0)
    return {"quarter_car_closed_form_1e6": closed_form_entry(car, road),
            "quarter_car_c_opt_1e6": c_opt_entry(car, road)}


if __name__ == "__main__":
    import json
    print(json.dumps(run(), indent=2))
