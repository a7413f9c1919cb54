"""Piecewise kernels at random points vs independent numerics."""

import numpy as np

from symsusp.generated import piecewise as gen


def _params(rng):
    return (rng.uniform(0.02, 0.4), rng.uniform(0.3, 1.0), rng.uniform(0.5, 3.0),
            rng.uniform(0.1, 0.9))


def test_response_quadratic_roots_are_fixed_points_of_the_averaged_flow(rng):
    n = 0
    while n < 40:
        z1, rho, w21, dl = _params(rng)
        a = dl * rng.uniform(1.01, 4.0)
        H = gen.response_coefficients(amplitude=a, clearance_ratio=dl, damping_ratio=z1,
                                      mass_ratio=rho, stiffness_frequency_ratio=w21)
        if H.discriminant < 0:
            continue
        for sgn in (-1, 1):
            W = (-H.H4 + sgn * np.sqrt(H.discriminant)) / (2 * H.H3)
            if not (H.H3 * (-H.H4 + sgn * np.sqrt(H.discriminant)) > 0):   # eq. 162
                continue
            w = np.sqrt(W)
            b = gen.steady_phase(amplitude=a, frequency_ratio=w, clearance_ratio=dl,
                                 damping_ratio=z1, mass_ratio=rho, stiffness_frequency_ratio=w21)
            r = gen.averaged_flow(amplitude=a, phase=b, frequency_ratio=w, clearance_ratio=dl,
                                  damping_ratio=z1, mass_ratio=rho, stiffness_frequency_ratio=w21)
            assert abs(r.a_rate) < 1e-9 and abs(r.beta_rate) < 1e-9
            assert abs(gen.amplitude_residual(amplitude=a, frequency_ratio=w, clearance_ratio=dl,
                                              damping_ratio=z1, mass_ratio=rho,
                                              stiffness_frequency_ratio=w21)) < 1e-9 * (
                abs(H.H3) * W * W + abs(H.H5))
            assert -np.pi < b < 0
            n += 1


def test_stability_vs_finite_differences(rng):
    n = 0
    while n < 30:
        z1, rho, w21, dl = _params(rng)
        a = dl * rng.uniform(1.05, 4.0)
        w = rng.uniform(0.5, 3.0)
        b = rng.uniform(-3.0, 0.0)
        h = 1e-6

        def F(x, y):
            r = gen.averaged_flow(amplitude=x, phase=y, frequency_ratio=w, clearance_ratio=dl,
                                  damping_ratio=z1, mass_ratio=rho, stiffness_frequency_ratio=w21)
            return np.array([float(r.a_rate), float(r.beta_rate)])
        J = np.column_stack([(F(a + h, b) - F(a - h, b)) / (2 * h),
                             (F(a, b + h) - F(a, b - h)) / (2 * h)])
        # at a steady state the derived p, q give J; check the (1,1), (2,1) entries that do
        # not depend on β being steady, and the full determinant at a steady β
        st = gen.stability(amplitude=a, frequency_ratio=w, clearance_ratio=dl, damping_ratio=z1,
                           stiffness_frequency_ratio=w21)
        assert abs(J[0, 0] + z1) < 1e-7
        # ∂β'/∂a = −(p+q)/a holds only at the steady state; evaluate there
        H = gen.response_coefficients(amplitude=a, clearance_ratio=dl, damping_ratio=z1,
                                      mass_ratio=rho, stiffness_frequency_ratio=w21)
        if H.discriminant < 0:
            continue
        W = (-H.H4 + np.sqrt(H.discriminant)) / (2 * H.H3)
        if W <= 0:
            continue
        w = np.sqrt(W)
        b = gen.steady_phase(amplitude=a, frequency_ratio=w, clearance_ratio=dl, damping_ratio=z1,
                             mass_ratio=rho, stiffness_frequency_ratio=w21)
        J = np.column_stack([(F(a + h, b) - F(a - h, b)) / (2 * h),
                             (F(a, b + h) - F(a, b - h)) / (2 * h)])
        st = gen.stability(amplitude=a, frequency_ratio=w, clearance_ratio=dl, damping_ratio=z1,
                           stiffness_frequency_ratio=w21)
        assert abs(J[1, 0] + (st.p + st.q) / a) < 1e-6 * (1 + abs(st.p + st.q))
        assert abs(np.linalg.det(J) - st.determinant) < 1e-6 * (1 + abs(st.determinant))
        n += 1


def test_linear_limit(rng):
    for _ in range(20):
        w, z1, rho = rng.uniform(0.2, 3), rng.uniform(0.02, 0.5), rng.uniform(0.3, 1)
        lin = gen.linear_amplitude(frequency_ratio=w, damping_ratio=z1, mass_ratio=rho)
        # steady state of u'' + 2ζu' + u = ρω² sin ωτ by the complex amplitude
        X = rho * w**2 / (1 - w**2 + 2j * z1 * w)
        assert abs(lin.amplitude - abs(X)) < 1e-12 * abs(X)
        assert abs(np.angle(np.exp(1j * (lin.phase - np.angle(X))))) < 1e-10
        r = gen.linear_flow(amplitude=lin.amplitude, phase=lin.phase, frequency_ratio=w,
                            damping_ratio=z1, mass_ratio=rho, stiffness_frequency_ratio=1.3)
        assert abs(r.a_rate) < 1e-12 and abs(r.beta_rate) < 1e-12
