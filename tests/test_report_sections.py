"""Report sections present numbers computed elsewhere: they import no integrator or
optimiser, and their thesis tables and validation checks give the numbers they gave
before the validators moved to symsusp.reference (pinned below, computed on Table 2.1
with the code as it was before the move; not thesis values).

Each comparison's tolerance follows from what is compared, never from a solver's last
digits (numpy, scipy or BLAS releases move those):

* closed forms and their round-off errors: 1e-10 relative, or round-off itself;
* an optimum's location: within its conditioning (``_argmin_resolution``) of an
  independent numerical optimisation;
* the worst error of a check whose reference is a solver run at a requested tolerance
  (an ODE integration, an optimiser, a fit, finite differences): only its bound is
  reproducible, so it must stay within the check's tolerance (``_within_bound``);
* a seeded sampling error (Monte Carlo, Welch): reproducible to the round-off of the long
  sums that form it, 1e-9 absolute on an error of order 1e-2.
"""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import symsusp.report
from symsusp.core.rig import DEFAULT_RIG
from symsusp.harmonic import analysis as H
from symsusp.harmonic.optimize import harmonic_ranges
from symsusp.nonlinear import piecewise as P
from symsusp.nonlinear import sensitivity

FORBIDDEN = ("scipy.integrate", "scipy.optimize")


def _imports(path: Path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            yield node.module
            yield from (f"{node.module}.{alias.name}" for alias in node.names)


def test_no_report_module_imports_an_integrator_or_optimiser():
    root = Path(symsusp.report.__file__).parent
    modules = sorted(root.rglob("*.py"))
    assert len(modules) >= 7
    bad = [(p.name, name) for p in modules for name in _imports(p)
           if any(name == f or name.startswith(f + ".") for f in FORBIDDEN)]
    assert bad == []


def test_the_import_check_sees_every_form():
    import tempfile
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "m.py"
        path.write_text("from scipy import optimize\nimport scipy.integrate as si\n"
                        "def f():\n    from scipy.optimize import brentq\n")
        names = set(_imports(path))
    assert {"scipy.optimize", "scipy.integrate", "scipy.optimize.brentq"} <= names


def _close(got, want, rtol=1e-10):
    assert got == pytest.approx(want, rel=rtol, abs=0.0)


def _close_abs(got, want, atol):
    assert abs(got - want) <= atol, (got, want, atol)


def _roundoff(got, want):
    """A check whose worst error is at round-off level stays there."""
    assert abs(got - want) <= 1e-12


def _within_bound(check):
    """The worst error of a solver-referenced check: positive, finite and inside the
    check's own tolerance (its digits are the solver's)."""
    assert 0.0 <= check.worst_error <= check.tolerance, (check.closed_form, check.worst_error)


#: Relative noise of one band-index evaluation (closed forms agree with quad to 1.2e-14).
BAND_NOISE = 64 * np.finfo(float).eps


def _argmin_resolution(objective, x):
    """How far the argmin x of a smooth objective is determined by evaluations whose
    relative noise is BAND_NOISE: f(x ± δ) − f(x) = BAND_NOISE·|f(x)| at
    δ = sqrt(2·BAND_NOISE·|f(x)| / f''(x)), f'' by central differences (step 1e-3 x)."""
    h = 1e-3 * x
    curvature = (objective(x + h) - 2 * objective(x) + objective(x - h)) / h**2
    assert curvature > 0, "not a minimum"
    return float(np.sqrt(2 * BAND_NOISE * abs(objective(x)) / curvature))


def _band_objective(goal, *, k=None, c=None):
    """RMS_a (comfort) or −AVG_p (power) on Table 2.1 over 2-9 Hz as a function of the
    one design variable (c or k) not given, 1/s² or W/m²."""
    def objective(x):
        ind = H.band_indices(DEFAULT_RIG, x if k is None else k, x if c is None else c,
                             2.0, 9.0)
        return float(ind.rms_a if goal == "comfort" else -ind.avg_p)
    return objective


def _is_argmin(found, objective, bracket):
    """``found`` is the minimum of ``objective`` as an independent optimiser (unbounded
    Brent from a bracket, not the bounded search symsusp uses) finds it, to within the
    argmin's conditioning, and no worse in value than that optimum beyond the noise."""
    ref = minimize_scalar(objective, bracket=bracket, method="brent",
                          options={"xtol": 1e-12}).x
    resolution = _argmin_resolution(objective, ref)
    assert abs(found - ref) <= 2 * resolution, (found, ref, resolution)
    assert objective(found) <= objective(ref) + 2 * BAND_NOISE * abs(objective(ref))


@pytest.fixture(scope="module")
def built(thesis_report):
    """Chapters 2-4 as built on Table 2.1 inside the report run (tests/conftest.py)."""
    return {name: thesis_report.sections[name]
            for name in ("ch2_damper", "ch3_harmonic", "ch4_stochastic")}


def _table(section, thesis):
    return next(t for t in section.tables if t.thesis == thesis)


def _check(section, start):
    return next(c for c in section.checks if c.closed_form.startswith(start))


def test_table_2_2_numbers(built):
    row = _table(built["ch2_damper"], "Table 2.2").rows[0]
    assert row[0] == 490
    _close(row[2], 304.0638638109608)
    _close(row[5], 0.1595495919830559)
    _roundoff(_check(built["ch2_damper"], "damper force").worst_error, 7.53594677764083e-14)


def test_chapter_3_numbers(built):
    s = built["ch3_harmonic"]
    t31 = _table(s, "Table 3.1").rows
    _close(t31[0][2], 10.158962491657311)
    _close(t31[1][4], 10.136082386869916)
    _close(t31[2][6], 14.232872162550276)
    # The optima are optimiser outputs: each is checked against an independent optimiser
    # within its conditioning (about 2e-7 of the value here), not pinned to its digits.
    k = DEFAULT_RIG.spring_constant
    optima = _table(s, "Sec. 3.4").rows
    _is_argmin(optima[0][3], _band_objective("comfort", k=k), (70.0, 80.0, 100.0))
    _is_argmin(optima[1][3], _band_objective("power", k=k), (500.0, 690.0, 900.0))
    assert [r[5] for r in optima] == ["interior", "interior"]
    ranges = harmonic_ranges(DEFAULT_RIG)
    (k_lo, k_hi), (c_lo, _) = ranges.k_range, ranges.c_range
    glob = _table(s, "Fig. 3.2").rows
    # comfort: the softest damping of the box, k interior; power: the hardest spring, c
    # interior (both with max λ inside the bounce limit 2, so the limit is not active)
    assert glob[0][3] == pytest.approx(c_lo, rel=1e-12) and k_lo < glob[0][2] < k_hi
    _is_argmin(glob[0][2], _band_objective("comfort", c=c_lo), (11000.0, 12700.0, 20000.0))
    assert glob[1][2] == pytest.approx(k_hi, rel=1e-12)
    _is_argmin(glob[1][3], _band_objective("power", k=k_hi), (200.0, 360.0, 600.0))
    assert max(glob[0][7], glob[1][7]) < 2.0
    _roundoff(_check(s, "energies per cycle").worst_error, 2.1005419625907962e-13)
    _roundoff(_check(s, "band means").worst_error, 9.170442183403793e-14)


def _figures_written(thesis_report, section):
    figures = thesis_report.path.parent / "figures"
    return all((figures / f.filename).stat().st_size > 1000 for f in section.figures)


def test_chapter_3_section(thesis_report):
    """Ch. 3 as built on Table 2.1 inside the report run: its figures, checks, Table 3.1
    and the eq. 24 erratum."""
    s = thesis_report.sections["ch3_harmonic"]
    assert {f.thesis for f in s.figures} >= {"Fig. 2.7", "Fig. 2.8", "Fig. 2.9", "Fig. 3.2",
                                            "Fig. 3.3", "Fig. 3.4", "Fig. 3.5", "Fig. 3.6"}
    assert _figures_written(thesis_report, s)
    assert all(c.passed for c in s.checks), [(c.closed_form, c.worst_error) for c in s.checks]
    assert next(e for e in s.errata if e.equation == "24").status == "differs"
    assert [r[0] for r in _table(s, "Table 3.1").rows] == [490, 60, 40, 10]


def test_chapter_7_section(thesis_report):
    """The quarter-car chapter as built on Table 2.1 inside the report run (the example
    car): figures written, checks passed, both tables filled."""
    s = thesis_report.sections["ch7_quarter_car"]
    assert s.figures and _figures_written(thesis_report, s)
    assert all(check.passed for check in s.checks)
    assert len(s.tables[0].rows) == 4 and s.tables[1].rows


def test_chapter_4_numbers(built):
    s = built["ch4_stochastic"]
    t42 = _table(s, "Table 4.2").rows
    _close(t42[1][6], 11.401661508987623)
    _close(t42[2][2], 12.358508172859214)
    _close(_table(s, "Fig. 4.2").rows[0][1], 1583.1538971078244)
    _within_bound(_check(s, "power-optimal damping"))       # golden-section reference
    _close_abs(_check(s, "E_P and RMS_a").worst_error, 0.007401164802801619, 1e-9)
    _close_abs(_check(s, "generated road profile").worst_error, 0.011815647739673807, 1e-9)
    _roundoff(_check(s, "E[a²], E[ż²], E[z²]").worst_error, 2.2304380564719395e-13)


def test_chapter_5_validators(thesis_report):
    """The Ch. 5 checks as ch5_nonlinear computes them inside the report run
    (tests/conftest.py): ``RP.least_squares_fit_error()``, ``RP.jacobian_fd_error`` at
    c_f = 50 N·s/m, ``RP.small_parameter_error(0.01)``, ``RP.hb_vs_time_error`` at 3, 4.2,
    6, 8, 9.3 Hz, ``RP.road_integration_error``, ``RP.averaged_flow_quadrature_error()``,
    ``RD.duffing_checks()`` and ``RD.average_power_formula_error`` on Table 2.1."""
    s = thesis_report.sections["ch5_nonlinear"]
    _within_bound(_check(s, "least-squares fit"))                 # Nelder-Mead reference
    _within_bound(_check(s, "det J of eqs. 164-167"))             # central differences
    # averaging vs harmonic balance at ε = 0.01: a method error of O(ε²) (the check's text
    # gives the ratio to ε = 0.005); harmonic balance converges by Newton to 1e-11 of the
    # state, so the error is reproducible far below 1e-8 absolute
    _close_abs(_check(s, "averaging amplitude, small-parameter").worst_error,
               0.00010851704153057075, 1e-8)
    _within_bound(_check(s, "harmonic balance sweep"))            # odeint, rtol 1e-10
    road = _check(s, "City-road stroke")                          # DOP853 on a kinked force
    assert road.points == 2000
    _within_bound(road)
    _roundoff(_check(s, "averaged flow eqs. 151-152").worst_error, 1.7763568394002505e-15)
    _roundoff(_check(s, "foci of eqs. 110-111").worst_error, 8.449950316671159e-15)
    small = _check(s, "multiple-scales amplitudes")
    assert small.points == 11
    # multiple scales vs harmonic balance (Newton to 1e-11): a method error of O(ε)
    _close_abs(small.worst_error, 0.07968468183661759, 1e-8)
    _roundoff(_check(s, "average powers eqs. 127-128").worst_error, 1.1693478968922654e-15)


def test_table_5_2_numbers():
    s = P.summary(P.PiecewiseRig(DEFAULT_RIG), 2, 10, "averaging")
    _close(s.linear.bandwidth_hz, 1.54279276935257)
    _close(s.nonlinear.E_p, 14.021869006862332)
    # a root found by brentq to xtol = 0.01 N·s/m lies within that of the root found to
    # 1e-9 (brentq's bound; the value between is the solver's, not the rig's)
    coarse = sensitivity.damping_for_linear_bandwidth(DEFAULT_RIG, 1.39, 50.0, xtol=0.01)
    fine = sensitivity.damping_for_linear_bandwidth(DEFAULT_RIG, 1.39, 50.0, xtol=1e-9)
    assert abs(coarse - fine) <= 0.01 + 4 * np.finfo(float).eps * fine
    assert sensitivity.summary_at(DEFAULT_RIG, fine).linear.bandwidth_hz == pytest.approx(
        1.39, rel=1e-8)
    low = sensitivity.summary_at(DEFAULT_RIG, 50.0)
    _close(low.nonlinear.E_p, 51.61864941366332)
    assert low.nonlinear.up.f_jump == pytest.approx(9.86, abs=5e-3)


def test_chapter_6_engine_check(thesis_report):
    """``control_ivp.engine_errors(rig, control_parameters(rig, initial_energy=0.5),
    SpeedHump(duration=0.4))`` on Table 2.1, as ch6_control computes it inside the report
    run (tests/conftest.py), not a second time here."""
    s = thesis_report.sections["ch6_control"]
    engine = _check(s, "control engine: bump peaks")
    assert engine.points == 9                                   # members
    _roundoff(engine.worst_error, 3.552713678800501e-15)
    _roundoff(_check(s, "passive harvested energy vs Ch. 2").worst_error,
              1.3322676295501878e-15)


def _evidence(section, equation):
    return next(e.evidence for e in section.errata if e.equation == equation)


def test_errata_evidence_from_reference(built):
    """The errata evidence computed by symsusp.reference.errata shows the numbers the
    sections printed before the move (non-round-off values, as formatted)."""
    ch3, ch4 = built["ch3_harmonic"], built["ch4_stochastic"]
    assert "printed 0.45; the printed form gives RMS_a = 707 1/s² instead of 1114 1/s²" \
        in _evidence(ch3, "24")
    assert "off by 0.231 (relative)" in _evidence(ch3, "28")
    assert "off by 0.231 on the k_e = 1.3 k_t rig" in _evidence(ch3, "30")
    assert "on the 120×120 design grid: min 0, max 1" == _evidence(ch3, "26, 35")
    assert "600 s: 0.3138 of the ISO one-sided target" in _evidence(ch4, "46, 51, 63, 72")
    assert ("8 complex value(s) out of 8 (e.g. -236.7+82.1i N·s/m vs symsusp 1593.8)"
            in _evidence(ch4, "70-71"))
    assert "at 200 random rigs" in _evidence(built["ch2_damper"], "14")
    for section in built.values():
        assert section.errata and all(e.evidence for e in section.errata)
