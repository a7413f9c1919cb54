"""Scattered-point benchmarks (issue 13): every public call path against a streaming pass.

A user who evaluates scattered points (Monte Carlo over vehicles, a list of candidate
designs) goes through the public calls with their checks on. Each entry times, in
alternation on the same input arrays (best of ``REPEATS``):

* symsusp's public call, checks on, results written into a preallocated result (``out=``,
  as the streaming pass writes into a preallocated array; the allocating call is timed
  too);
* a streaming pass ``np.add(x, y, out=out)`` over the same 10⁶-element inputs (the
  memory-bound floor), in the alternation and on its own, back to back (faster: its arrays
  stay hot): ``ratio_to_streaming_pass`` = symsusp / the faster of the two, to meet
  ``target_ratio_to_streaming_pass``;
* a hand-written NumPy version of the same closed forms (whole-array expressions, no
  checks): ``ratio`` = hand-written / symsusp (symsusp must beat it, ratio > 1).

Entries:

* ``stochastic_metrics_scattered_1e6``: :func:`symsusp.stochastic.analysis.metrics` (RMS_a
  thesis-weighted, E[a²], E[ż²], E_P, RMS stroke) of the thesis rig on the City road at
  10⁶ random (k, c). The hand-written version evaluates the same factored forms (the
  rig model's ``design_factor_coefficients``) as whole-array NumPy polynomials. Accuracy:
  worst relative deviation from the general generated kernels (``stochastic_response``,
  ``expected_power``) over all points.
* ``stochastic_c_opt_scattered_1e6``: :func:`symsusp.stochastic.analysis.power_optimal_damping`
  at 10⁶ random (k, V, W), into ``out=``; the hand-written version is NumPy's batched
  companion-matrix roots of the generated quartic (``np.linalg.eigvals``) on a 10⁴-point
  subsample.
* ``quarter_car_metrics_scattered_1e6``: :func:`symsusp.stochastic.quarter_car.design_metrics`
  (seven metrics) of the example car at 10⁶ random (k, c); accuracy against the general
  path (Åström's recursion) on 2·10⁴ of the points.
* ``quarter_car_c_opt_scattered_1e6``: :meth:`symsusp.models.Model.power_optimal_damping`
  for 10⁶ random variants of the example car (c_t = 0: the derived closed form), into
  ``out=``.
"""

from __future__ import annotations


import numpy as np

from bench._timing import alternating, relative_deviation, versus_streaming
from symsusp.core.rig import DEFAULT_RIG
from symsusp.generated import stochastic as gen
from symsusp.stochastic import analysis as st
from symsusp.stochastic import quarter_car as qc

N = 1_000_000
REPEATS = 15


def _hand_written(forms, names, k, c):
    """The factored closed forms as whole-array NumPy expressions (what a user writes)."""
    def poly(name):
        rows = forms.tables[name]
        total = 0.0
        for i, row in enumerate(rows):
            total = total + k**i * sum(a * c**j for j, a in enumerate(row))
        return total

    used = {f for name in names for f in forms.plans[name][1]}
    values = {name: poly(name) for name in used}
    out = {}
    for name in names:
        gain, factors = forms.plans[name]
        v = gain
        for f, e in factors.items():
            v = v * values[f] ** e
        out[name] = v
    return out


RIG_KEYS = ("body_acceleration_thesis", "stroke_velocity", "harvested_power", "stroke")


def _hand_written_metrics(forms, k, c):
    out = _hand_written(forms, RIG_KEYS, k, c)
    e_a2 = out["body_acceleration_thesis"]
    return (np.sqrt(e_a2), e_a2, out["stroke_velocity"], out["harvested_power"],
            np.sqrt(out["stroke"]))


def metrics_entry(rig):
    road = st.situation("city").road()
    rng = np.random.default_rng(13)
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, N)
    c = rng.uniform(0.02, 1.0, N) * rig.maximum_damping
    result = st.metrics(rig, road, k, c)                     # warm-up, and the out= target
    params = {"sprung_mass": rig.sprung_mass, "inherent_damping": rig.inherent_damping,
              "inertance": rig.inertance, "spring_constant": k, "electrical_damping": c}
    forms = st._RIG_MODEL._design_forms(road, params, rig.maximum_damping, (
        ("harvested_power", rig.back_emf_constant / rig.torque_constant),))
    stream_out = np.empty(N)
    t_sym, t_alloc, t_nocheck, t_stream, t_hand = alternating([
        lambda: st.metrics(rig, road, k, c, out=result),
        lambda: st.metrics(rig, road, k, c),
        lambda: st.metrics(rig, road, k, c, check=False, out=result),
        lambda: np.add(k, c, out=stream_out),
        lambda: _hand_written_metrics(forms, k, c),
    ], REPEATS)
    general = st._metrics_general(rig, road, k, c, "thesis", check=False)
    hand = _hand_written_metrics(forms, k, c)
    fields = ("rms_a", "E_a2", "E_zdot2", "E_P", "rms_relative_displacement")
    deviation = max(relative_deviation(getattr(result, f), getattr(general, f)) for f in fields)
    hand_deviation = max(relative_deviation(h, getattr(result, f)) for h, f in zip(hand, fields))
    ns = lambda t: 1e9 * t / N                                   # noqa: E731
    return {
        "what": "metrics(rig, road, k, c, out=result): RMS_a, E[a²], E[ż²], E_P, RMS stroke "
                "at 10⁶ random (k, c), thesis rig, City road, checks on (Hurwitz: k > 0 and "
                "c_f + c > 0 per block; finite outputs)",
        "ns_per_point": ns(t_sym),
        "allocating_ns_per_point": ns(t_alloc),
        "checks_off_ns_per_point": ns(t_nocheck),
        **versus_streaming(t_sym, t_stream, k, c, stream_out, N, 30.0),
        "baseline": "hand-written NumPy: the same factored closed forms as whole-array "
                    "polynomial expressions (no checks)",
        "baseline_ns_per_point": ns(t_hand),
        "ratio": t_hand / t_sym,
        "max_relative_deviation_from_general_kernels": deviation,
        "per_point_work": dict(forms.work(RIG_KEYS),
                               square_roots=2, check_reductions=3),
        "max_relative_deviation_hand_written": hand_deviation,
        "points": N,
        "timing": f"best of {REPEATS}, all five timed in alternation; time.perf_counter",
    }


def c_opt_entry(rig):
    rng = np.random.default_rng(14)
    k = rng.uniform(rig.spring_constant_low, rig.spring_constant_high, N)
    V = rng.uniform(10.0, 150.0, N) / 3.6
    W = rng.uniform(0.05, 0.5, N)
    road = st.Road(st.situation("city").road().roughness, V, W)
    c_opt = st.power_optimal_damping(rig, road, k)
    stream_out = np.empty(N)
    sub = slice(0, 10_000)
    c_max = rig.maximum_damping

    def hand_written():
        co = gen.power_optimum_polynomial(
            spring_constant=k[sub], sprung_mass=rig.sprung_mass,
            inherent_damping=rig.inherent_damping, inertance=rig.inertance, speed=V[sub],
            footprint=W[sub], **st._chain(rig))
        p = np.stack([co.p_0, co.p_1, co.p_2, co.p_3], axis=-1) / co.p_4[:, None]
        companion = np.zeros((p.shape[0], 4, 4))
        companion[:, 1:, :3] = np.eye(3)
        companion[:, :, 3] = -p
        roots = np.linalg.eigvals(companion)
        real = np.where(np.abs(roots.imag) < 1e-9 * np.abs(roots), roots.real, np.nan)
        inside = np.where((real > 0) & (real < c_max), real, -np.inf)
        return inside.max(axis=1)

    result = np.empty(N)
    t_sym, t_alloc, t_stream, t_hand = alternating([
        lambda: st.power_optimal_damping(rig, road, k, out=result),
        lambda: st.power_optimal_damping(rig, road, k),
        lambda: np.add(k, V, out=stream_out),
        hand_written,
    ], REPEATS)
    t_hand *= N / 10_000
    hand = hand_written()
    deviation = float(np.nanmax(np.abs(hand / c_opt[sub] - 1)))
    ns = lambda t: 1e9 * t / N                                   # noqa: E731
    return {
        "what": "power_optimal_damping(rig, Road(G_d, V, W), k, out=result) at 10⁶ random "
                "(k, V, W), thesis rig, 10-150 km/h, W 0.05-0.5 m",
        "ns_per_point": ns(t_sym),
        "allocating_ns_per_point": ns(t_alloc),
        **versus_streaming(t_sym, t_stream, k, V, stream_out, N, 40.0),
        "baseline": "hand-written NumPy: batched companion-matrix eigenvalues of the generated "
                    "quartic (np.linalg.eigvals), the largest real root in (0, c_max); "
                    "timed on 10⁴ points and scaled",
        "baseline_ns_per_point": ns(t_hand),
        "ratio": t_hand / t_sym,
        "max_relative_deviation_hand_written": deviation,
        "points": N,
        "timing": f"best of {REPEATS}, timed in alternation; time.perf_counter",
    }


QUARTER_CAR_FIELDS = {"rms_body_acceleration": "body_acceleration_thesis",
                      "rms_suspension_travel": "suspension_travel",
                      "rms_tyre_deflection": "tyre_deflection",
                      "rms_dynamic_tyre_load": "dynamic_tyre_load",
                      "E_zdot2": "stroke_velocity", "E_P": "harvested_power",
                      "P_damper": "damper_power"}


def quarter_car_metrics_entry():
    car = qc.example_car()
    road = st.Road.from_class("C", 50 / 3.6, footprint=0.0)
    rng = np.random.default_rng(15)
    k = rng.uniform(car.spring_constant_low, car.spring_constant_high, N)
    c = rng.uniform(0.02, 0.99, N) * car.maximum_damping
    result = qc.design_metrics(car, road, k, c)
    p = qc.vehicle_parameters(car)
    p.update(spring_constant=k, electrical_damping=c)
    kappa = car.back_emf_constant / car.torque_constant
    forms = qc.MODEL._design_forms(road, p, car.maximum_damping,
                                   (("harvested_power", kappa),))
    names = tuple(QUARTER_CAR_FIELDS.values())
    stream_out = np.empty(N)

    def hand_written():
        out = _hand_written(forms, names, k, c)
        for key in names[:4]:
            out[key] = np.sqrt(out[key])
        return out

    t_sym, t_alloc, t_stream, t_hand = alternating([
        lambda: qc.design_metrics(car, road, k, c, out=result),
        lambda: qc.design_metrics(car, road, k, c),
        lambda: np.add(k, c, out=stream_out),
        hand_written,
    ], REPEATS)
    sub = slice(0, 20_000)
    saved = qc.MODEL.design
    qc.MODEL.design = None
    try:
        general = qc.design_metrics(car, road, k[sub], c[sub])
    finally:
        qc.MODEL.design = saved
    deviation = max(relative_deviation(getattr(result, f)[sub], getattr(general, f))
                    for f in QUARTER_CAR_FIELDS)
    hand = hand_written()
    hand_deviation = max(relative_deviation(hand[key], getattr(result, f))
                         for f, key in QUARTER_CAR_FIELDS.items())
    ns = lambda t: 1e9 * t / N                                   # noqa: E731
    return {
        "what": "quarter_car.design_metrics(car, road, k, c, out=result): the seven metrics "
                "(thesis-weighted body acceleration, travel, tyre deflection and load, E[ż²], "
                "E_P, P_damper) of the example car at 10⁶ random (k, c), City road, point "
                "contact, checks on",
        "ns_per_point": ns(t_sym),
        "allocating_ns_per_point": ns(t_alloc),
        **versus_streaming(t_sym, t_stream, k, c, stream_out, N, 30.0),
        "baseline": "hand-written NumPy: the same factored closed forms as whole-array "
                    "polynomial expressions (no checks)",
        "baseline_ns_per_point": ns(t_hand),
        "ratio": t_hand / t_sym,
        "max_relative_deviation_from_general_path": deviation,
        # the RMS metrics are square roots written from the variances in the program
        "per_point_work": dict(forms.work(names, roots=tuple(
            key for f, key in QUARTER_CAR_FIELDS.items() if f.startswith("rms_"))),
            check_reductions=3),
        "general_path": "Model.variance by Åström's recursion on the generated transfer "
                        "functions, 2·10⁴ of the points",
        "max_relative_deviation_hand_written": hand_deviation,
        "points": N,
        "timing": f"best of {REPEATS}, timed in alternation; time.perf_counter",
    }


def quarter_car_c_opt_entry():
    car = qc.example_car()
    road = st.Road.from_class("C", 50 / 3.6, footprint=0.0)
    rng = np.random.default_rng(16)
    p = qc.vehicle_parameters(car)
    p.pop("electrical_damping")
    p.update(sprung_mass=rng.uniform(200, 600, N), unsprung_mass=rng.uniform(20, 70, N),
             spring_constant=rng.uniform(1.2e4, 5e4, N),
             tyre_stiffness=rng.uniform(1.5e5, 3e5, N), inherent_damping=rng.uniform(20, 500, N))
    c_max = car.maximum_damping
    stream_out = np.empty(N)
    result = np.empty(N)
    c_f = p["inherent_damping"]
    t_sym, t_alloc, t_stream, t_hand = alternating([
        lambda: qc.MODEL.power_optimal_damping(road, c_max, out=result, **p),
        lambda: qc.MODEL.power_optimal_damping(road, c_max, **p),
        lambda: np.add(p["spring_constant"], c_f, out=stream_out),
        lambda: np.minimum(np.sqrt(c_f * (c_f + c_max)) - c_f, c_max),
    ], REPEATS)
    ns = lambda t: 1e9 * t / N                                   # noqa: E731
    return {
        "what": "Model.power_optimal_damping(road, c_max, out=result, ...) for 10⁶ random "
                "example-car variants (m_s, m_u, k, k_t, c_f), c_t = 0: the derived closed form",
        "ns_per_point": ns(t_sym),
        "allocating_ns_per_point": ns(t_alloc),
        **versus_streaming(t_sym, t_stream, p["spring_constant"], c_f, stream_out, N, 40.0),
        "baseline": "hand-written NumPy of the same closed form, √(c_f·(c_f + c_max)) − c_f",
        "baseline_ns_per_point": ns(t_hand),
        "ratio": t_hand / t_sym,
        "points": N,
        "timing": f"best of {REPEATS}, timed in alternation; time.perf_counter",
    }


def run(quiet: bool = False) -> dict:
    rig = DEFAULT_RIG
    return {"stochastic_metrics_scattered_1e6": metrics_entry(rig),
            "stochastic_c_opt_scattered_1e6": c_opt_entry(rig),
            "quarter_car_metrics_scattered_1e6": quarter_car_metrics_entry(),
            "quarter_car_c_opt_scattered_1e6": quarter_car_c_opt_entry()}


if __name__ == "__main__":
    import json
    print(json.dumps(run(), indent=2))
