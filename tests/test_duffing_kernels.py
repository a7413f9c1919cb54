"""Duffing kernels at random points vs independent numerics (quadrature, differences,
linear solves)."""

import math

import numpy as np
from scipy.integrate import quad

from symsusp.generated import duffing as gen
from symsusp.core.rig import Rig


def test_modulation_equals_numerical_first_order_averaging(rng):
    # u'' + ω*²u = ε[2σu − 2μu' − k u³ + f cos ω*t] + O(ε²); u = a cos ψ, ψ = ω*t − γ:
    # da/dT1 = −<h sin ψ>, a dγ/dT1 = <h cos ψ> (variation of parameters, averaged)
    for _ in range(20):
        a, g, s = rng.uniform(0.1, 5), rng.uniform(0, 2 * np.pi), rng.uniform(-5, 25)
        mu, f, k = rng.uniform(0.1, 2), rng.uniform(1, 20), rng.uniform(-2, 2)

        def h(psi):
            return (2 * s * a * np.cos(psi) + 2 * mu * a * np.sin(psi)
                    - k * a**3 * np.cos(psi) ** 3 + f * np.cos(psi + g))
        ap = -quad(lambda x: h(x) * np.sin(x), 0, 2 * np.pi, epsabs=1e-13)[0] / (2 * np.pi)
        agp = quad(lambda x: h(x) * np.cos(x), 0, 2 * np.pi, epsabs=1e-13)[0] / (2 * np.pi)
        r = gen.modulation(amplitude=a, gamma=g, sigma=s, mu=mu, forcing=f, cubic_stiffness=k)
        assert abs(r.a_rate - ap) < 1e-10 * (1 + abs(ap))
        assert abs(r.gamma_rate * a - agp) < 1e-10 * (1 + abs(agp))


def test_frequency_response_and_phase_are_fixed_points(rng):
    for _ in range(50):
        mu, f, k = rng.uniform(0.1, 2), rng.uniform(1, 20), rng.uniform(0.1, 2)
        a = rng.uniform(0.01, 0.999) * f / (2 * mu)
        for s in gen.frequency_response(amplitude=a, mu=mu, forcing=f, cubic_stiffness=k):
            g = gen.steady_phase(amplitude=a, sigma=s, mu=mu, forcing=f, cubic_stiffness=k)
            r = gen.modulation(amplitude=a, gamma=g, sigma=s, mu=mu, forcing=f, cubic_stiffness=k)
            assert abs(r.a_rate) < 1e-10 * f and abs(r.gamma_rate * a) < 1e-10 * f * (1 + abs(s))
        # eq. 115 gives back σ from the phase
        s_plus = gen.frequency_response(amplitude=a, mu=mu, forcing=f,
                                        cubic_stiffness=k).sigma_plus
        g = gen.steady_phase(amplitude=a, sigma=s_plus, mu=mu, forcing=f, cubic_stiffness=k)
        back = gen.phase_response(gamma=g, mu=mu, forcing=f, cubic_stiffness=k)
        assert abs(back.amplitude - a) < 1e-9 * a
        assert abs(back.sigma - gen.frequency_response(amplitude=a, mu=mu, forcing=f,
                                                       cubic_stiffness=k).sigma_plus) < 1e-8 * (
            1 + abs(back.sigma))


def test_stability_determinant_vs_finite_differences(rng):
    for _ in range(30):
        mu, f, k = rng.uniform(0.1, 2), rng.uniform(1, 20), rng.uniform(0.1, 2)
        a = rng.uniform(0.05, 0.95) * f / (2 * mu)
        s = gen.frequency_response(amplitude=a, mu=mu, forcing=f,
                                   cubic_stiffness=k)[rng.integers(2)]
        g = gen.steady_phase(amplitude=a, sigma=s, mu=mu, forcing=f, cubic_stiffness=k)
        h = 1e-6

        def F(x, y):
            r = gen.modulation(amplitude=x, gamma=y, sigma=s, mu=mu, forcing=f, cubic_stiffness=k)
            return np.array([float(r.a_rate), float(r.gamma_rate)])
        J = np.column_stack([(F(a + h, g) - F(a - h, g)) / (2 * h),
                             (F(a, g + h) - F(a, g - h)) / (2 * h)])
        det = float(gen.stability(amplitude=a, sigma=s, mu=mu, cubic_stiffness=k).determinant)
        assert abs(np.linalg.det(J) - det) < 1e-6 * (1 + abs(det))
        assert abs(np.trace(J) + 2 * mu) < 1e-6


def test_amplitude_cubic_roots_solve_eq_114(rng):
    for _ in range(30):
        s, mu = rng.uniform(-5, 25), rng.uniform(0.1, 2)
        f, k = rng.uniform(1, 20), rng.uniform(0.1, 2)
        c = gen.amplitude_cubic(sigma=s, mu=mu, forcing=f, cubic_stiffness=k)
        for A2 in np.roots([float(c.c3), float(c.c2), float(c.c1), float(c.c0)]):
            if abs(A2.imag) > 1e-9 or A2.real <= 0:
                continue
            a = math.sqrt(A2.real)
            assert abs((s - 3 / 8 * k * a * a) ** 2 + mu * mu - f * f / (4 * a * a)) < 1e-8 * (
                f * f / (4 * a * a))


def test_inductor_circuit_vs_kirchhoff_solve(rng):
    rig = Rig()
    d = rig.screw_lead / (2 * math.pi)
    K = rig.back_emf_constant * rig.gear_ratio * rig.gearhead_efficiency
    for _ in range(20):
        z, zd = rng.uniform(-0.02, 0.02), rng.uniform(-1, 1)
        alpha, R = rng.uniform(0.01, 5), rng.uniform(5, 1000)
        E = K * zd / (d * rig.screw_efficiency)
        phi = K * z / (d * rig.screw_efficiency)
        # unknowns (I, V): V + R_int I = E ; I − V/R_load = α φ³
        I, V = np.linalg.solve([[rig.internal_resistance, 1.0], [1.0, -1.0 / R]],
                               [E, alpha * phi**3])
        er = rig.call(gen.electrical_response, stroke=z, stroke_velocity=zd,
                      inductor_nonlinearity=alpha, load_resistance=R)
        assert abs(er.current_inductor - I) < 1e-10 * (abs(I) + 1e-12)
        assert abs(er.voltage_inductor - V) < 1e-10 * (abs(V) + 1e-12)
        assert abs(er.power_inductor - V * I) < 1e-10 * (abs(V * I) + 1e-12)
        # cubic stiffness: the z³ part of the damper force F_b = k_g η_g k_t I_cubic/(d η_b)
        kN = float(rig.call(gen.cubic_stiffness, inductor_nonlinearity=alpha,
                            load_resistance=R))
        I_cubic = R * alpha * phi**3 / (rig.internal_resistance + R)
        F_cubic = rig.gear_ratio * rig.gearhead_efficiency * rig.torque_constant * I_cubic / (
            d * rig.screw_efficiency)
        assert abs(kN * z**3 - F_cubic) < 1e-10 * abs(F_cubic)
