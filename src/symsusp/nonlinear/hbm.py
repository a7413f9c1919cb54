"""Exact numerical reference for forced nonlinear oscillators (thesis Ch. 5).

Harmonic balance with the alternating frequency-time scheme (FFT-sized sampling of the
restoring force, so non-smooth springs work), pseudo-arclength continuation through the
turning points, and a Floquet stability test (monodromy matrix of the linearised motion
about each periodic solution). The oscillator, in nondimensional time τ, is

    x'' + c x' + g(x) = ω² (P_c cos ωτ + P_s sin ωτ),   ω = ω_0 + s λ,

with an odd restoring force g (so only odd harmonics appear). ``λ`` is the continuation
parameter (the detuning σ for the Duffing system, ω01 for the piecewise spring).
Everything here is nondimensional; the callers convert to SI.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np


@dataclass(frozen=True)
class Oscillator:
    """x'' + c x' + g(x) = ω²(P_c cos ωτ + P_s sin ωτ), ω = omega_offset + omega_scale·λ.

    Attributes
    ----------
    damping : float
        Linear damping coefficient c, 1.
    restoring : callable
        Odd restoring force g(x), vectorised, 1.
    stiffness : callable
        Its derivative g'(x), vectorised, 1.
    forcing_cos, forcing_sin : float
        P_c, P_s (forcing amplitude divided by ω²), 1.
    omega_offset, omega_scale : float
        ω = omega_offset + omega_scale·λ (frequency of the parameter λ), 1.
    """

    damping: float
    restoring: Callable
    stiffness: Callable
    forcing_cos: float = 1.0
    forcing_sin: float = 0.0
    omega_offset: float = 0.0
    omega_scale: float = 1.0

    def omega(self, lam):
        """Excitation frequency ω = offset + scale·λ (nondimensional) for the parameter λ."""
        return self.omega_offset + self.omega_scale * np.asarray(lam, dtype=float)


@dataclass
class Branch:
    """A continued branch of periodic solutions.

    Attributes
    ----------
    parameter : ndarray (M,)
        λ at each point.
    coefficients : ndarray (M, 2H)
        Fourier coefficients (a1, b1, a3, b3, ...) of x(θ), θ = ωτ.
    stable : ndarray of bool (M,)
        Floquet-stable (all multipliers inside the unit circle).
    multipliers : ndarray (M, 2)
        Floquet multipliers.
    folds : ndarray
        λ at the turning points (quadratic interpolation over arclength).
    """

    parameter: np.ndarray
    coefficients: np.ndarray
    stable: np.ndarray
    multipliers: np.ndarray
    folds: np.ndarray = field(default_factory=lambda: np.zeros(0))


class HarmonicBalance:
    """Harmonic balance (AFT) with ``harmonics`` odd harmonics and ``samples`` time samples.

    Parameters
    ----------
    oscillator : Oscillator
        The system.
    harmonics : int
        Number of odd harmonics (1, 3, ..., 2H−1).
    samples : int
        Samples per period for the frequency-time transform.
    """

    def __init__(self, oscillator: Oscillator, harmonics: int = 9, samples: int = 256):
        self.osc = oscillator
        self.orders = 2 * np.arange(harmonics) + 1
        self.size = 2 * harmonics
        theta = 2 * np.pi * np.arange(samples) / samples
        kt = np.outer(theta, self.orders)
        basis = np.empty((samples, self.size))
        basis[:, 0::2] = np.cos(kt)
        basis[:, 1::2] = np.sin(kt)
        self.basis = basis
        self.projection = 2.0 / samples * basis.T
        k = np.repeat(self.orders.astype(float), 2)
        self._d2 = np.diag(k**2)                   # −d²/dθ² on (a_k, b_k)
        d1 = np.zeros((self.size, self.size))      # d/dθ: cos → −k sin, sin → k cos
        i = np.arange(0, self.size, 2)
        d1[i, i + 1] = self.orders
        d1[i + 1, i] = -self.orders
        self._d1 = d1
        self.samples = samples
        if 2 * (2 * harmonics - 1) >= samples // 2:
            raise ValueError("samples too small for the harmonics (aliasing)")
        jj, kk = np.meshgrid(self.orders, self.orders, indexing="ij")
        self._diff = np.abs(jj - kk)
        self._sum = jj + kk
        self._sgn = np.sign(kk - jj)
        self.forcing = np.zeros(self.size)
        self.forcing[0] = oscillator.forcing_cos
        self.forcing[1] = oscillator.forcing_sin

    # -- residual ---------------------------------------------------------------------
    def _linear(self, omega):
        """Block matrix of x'' + c x' on the coefficients and its ω-derivative."""
        c = self.osc.damping
        return (-omega**2 * self._d2 + c * omega * self._d1,
                -2 * omega * self._d2 + c * self._d1)

    # -- alternating frequency-time transforms (batched over the first axis) ----------
    def to_time(self, coeffs):
        """x(θ_j) at the AFT samples from coefficients (…, 2H), by an inverse real FFT."""
        coeffs = np.atleast_2d(coeffs)
        spec = np.zeros((coeffs.shape[0], self.samples // 2 + 1), dtype=complex)
        spec[:, self.orders] = self.samples / 2 * (coeffs[:, 0::2] - 1j * coeffs[:, 1::2])
        return np.fft.irfft(spec, n=self.samples, axis=1)

    def _spectrum(self, values):
        F = np.fft.rfft(values, axis=1) * (2.0 / self.samples)
        return F.real, -F.imag                     # cos and sin coefficients c_m, s_m

    def to_coefficients(self, values):
        """Odd-harmonic coefficients (…, 2H) of samples (…, N) (the AFT projection)."""
        c, s = self._spectrum(np.atleast_2d(values))
        out = np.empty((c.shape[0], self.size))
        out[:, 0::2] = c[:, self.orders]
        out[:, 1::2] = s[:, self.orders]
        return out

    def jacobian_of_force(self, slopes):
        """∂G/∂X from samples of g'(x(θ)) (B, N): products of harmonics by index."""
        c, s = self._spectrum(np.atleast_2d(slopes))
        d, m, sg = self._diff, self._sum, self._sgn
        B = c.shape[0]
        J = np.empty((B, self.size, self.size))
        J[:, 0::2, 0::2] = 0.5 * (c[:, d] + c[:, m])
        J[:, 0::2, 1::2] = 0.5 * (s[:, m] + sg * s[:, d])
        J[:, 1::2, 0::2] = 0.5 * (s[:, m] - sg * s[:, d])
        J[:, 1::2, 1::2] = 0.5 * (c[:, d] - c[:, m])
        return J

    def residual(self, coeffs, lam):
        """Residual R(X, λ) and the Jacobians ∂R/∂X, ∂R/∂λ."""
        omega = float(self.osc.omega(lam))
        L, dL = self._linear(omega)
        x = self.to_time(coeffs)
        G = self.to_coefficients(self.osc.restoring(x))[0]
        dG = self.jacobian_of_force(self.osc.stiffness(x))[0]
        R = L @ coeffs + G - omega**2 * self.forcing
        dR_dlam = (dL @ coeffs - 2 * omega * self.forcing) * self.osc.omega_scale
        return R, L + dG, dR_dlam

    def linear_guess(self, lam, stiffness=1.0):
        """First-harmonic coefficients of the linearised response (g ≈ stiffness·x)."""
        omega = float(self.osc.omega(lam))
        c = self.osc.damping
        M = np.array([[stiffness - omega**2, c * omega], [-c * omega, stiffness - omega**2]])
        X = np.zeros(self.size)
        X[:2] = np.linalg.solve(M, omega**2 * self.forcing[:2])
        return X

    def solve(self, lam, guess, tol=1e-11, max_iter=60):
        """Damped Newton solve at fixed λ (backtracking on |R|); returns (X, converged)."""
        X = np.array(guess, dtype=float)
        R, J, _ = self.residual(X, lam)
        norm = np.linalg.norm(R)
        for _ in range(max_iter):
            step = np.linalg.solve(J, -R)
            t = 1.0
            while True:
                Xn = X + t * step
                Rn, Jn, _ = self.residual(Xn, lam)
                nn = np.linalg.norm(Rn)
                if nn < norm or t < 1e-3:
                    break
                t /= 2
            X, R, J, norm = Xn, Rn, Jn, nn
            if np.max(np.abs(t * step)) < tol * (1 + np.max(np.abs(X))):
                return X, True
        return X, False

    def solve_many(self, lams, guesses, tol=1e-11, max_iter=30):
        """Newton solves at many λ at once (batched linear algebra).

        Returns
        -------
        X : ndarray (B, 2H)
        converged : ndarray of bool (B,)
        """
        X = np.array(guesses, dtype=float)
        omega = np.atleast_1d(self.osc.omega(lams))[:, None, None]
        c = self.osc.damping
        L = -omega**2 * self._d2 + c * omega * self._d1
        Fw = omega[:, :, 0] ** 2 * self.forcing
        done = np.zeros(len(X), dtype=bool)
        for _ in range(max_iter):
            x = self.to_time(X)
            R = (np.einsum("bij,bj->bi", L, X) + self.to_coefficients(self.osc.restoring(x))
                 - Fw)
            J = L + self.jacobian_of_force(self.osc.stiffness(x))
            step = np.linalg.solve(J, -R[..., None])[..., 0]
            X += step
            done = np.max(np.abs(step), axis=1) < tol * (1 + np.max(np.abs(X), axis=1))
            if done.all():
                break
        return X, done

    # -- continuation -----------------------------------------------------------------
    def _tangent(self, y, previous):
        R, JX, Jl = self.residual(y[:-1], y[-1])
        A = np.column_stack([JX, Jl])
        if previous is None:
            # null vector of [JX, Jl]: the last right singular vector
            t = np.linalg.svd(A)[2][-1]
        else:
            t = np.linalg.solve(np.vstack([A, previous]), np.r_[np.zeros(len(R)), 1.0])
        return t / np.linalg.norm(t)

    def continuation(self, lam_start, lam_end, guess=None, step=0.05, step_min=1e-6,
                     step_max=None, max_points=5000, tol=1e-10):
        """Trace the branch from λ = lam_start until λ leaves [lam_start, lam_end].

        Returns
        -------
        Branch
            Points, stability (Floquet) and turning points.
        """
        step_max = step_max or 20 * step
        X0 = self.linear_guess(lam_start) if guess is None else guess
        X0, ok = self.solve(lam_start, X0)
        if not ok:
            raise RuntimeError(f"harmonic balance did not converge at λ = {lam_start}")
        y = np.r_[X0, lam_start]
        t = self._tangent(y, None)
        if t[-1] * (lam_end - lam_start) < 0:
            t = -t
        points = [y.copy()]
        ds = step
        lo, hi = min(lam_start, lam_end), max(lam_start, lam_end)
        while len(points) < max_points:
            yp = y + ds * t
            yn = yp.copy()
            converged = False
            for it in range(12):
                R, JX, Jl = self.residual(yn[:-1], yn[-1])
                A = np.vstack([np.column_stack([JX, Jl]), t])
                rhs = -np.r_[R, t @ (yn - yp)]
                delta = np.linalg.solve(A, rhs)
                yn += delta
                if np.max(np.abs(delta)) < tol * (1 + np.max(np.abs(yn))):
                    converged = True
                    break
            if not converged or np.linalg.norm(yn - y) > 3 * ds:
                ds /= 2
                if ds < step_min:
                    break
                continue
            tn = self._tangent(yn, t)
            if tn @ t < 0:
                tn = -tn
            y, t = yn, tn
            points.append(y.copy())
            if it <= 3:
                ds = min(ds * 1.5, step_max)
            if not (lo - 1e-12 <= y[-1] <= hi + 1e-12):
                break
        pts = np.array(points)
        lam = pts[:, -1]
        coeffs = pts[:, :-1]
        mult = self.floquet(coeffs, lam)
        stable = np.max(np.abs(mult), axis=1) < 1 + 1e-6
        return Branch(lam, coeffs, stable, mult, fold_points(pts))

    # -- stability --------------------------------------------------------------------
    def floquet(self, coeffs, lam, steps=800):
        """Floquet multipliers of the periodic solutions (RK4 monodromy, vectorised).

        Parameters
        ----------
        coeffs : ndarray (M, 2H)
        lam : ndarray (M,)

        Returns
        -------
        ndarray (M, 2), complex
        """
        coeffs = np.atleast_2d(coeffs)
        omega = np.atleast_1d(self.osc.omega(lam))
        c = self.osc.damping
        h = 2 * np.pi / steps
        theta = h * np.arange(2 * steps + 1) / 2                  # half steps
        kt = np.outer(theta, self.orders)
        basis = np.empty((len(theta), self.size))
        basis[:, 0::2] = np.cos(kt)
        basis[:, 1::2] = np.sin(kt)
        x = coeffs @ basis.T                                     # (M, 2S+1)
        kx = self.osc.stiffness(x) / omega[:, None]              # g'/ω at half steps
        cw = (c / omega)[:, None]
        iw = (1.0 / omega)[:, None]
        # both columns of Φ at once: y = (displacement row, rate row), each (M, 2)
        y0 = np.tile([1.0, 0.0], (len(omega), 1))
        y1 = np.tile([0.0, 1.0], (len(omega), 1))
        for s_ in range(steps):
            i = 2 * s_
            ka, km, kb = kx[:, i:i + 1], kx[:, i + 1:i + 2], kx[:, i + 2:i + 3]
            a0 = iw * y1
            a1 = -ka * y0 - cw * y1
            t0, t1 = y0 + h / 2 * a0, y1 + h / 2 * a1
            b0 = iw * t1
            b1 = -km * t0 - cw * t1
            t0, t1 = y0 + h / 2 * b0, y1 + h / 2 * b1
            c0 = iw * t1
            c1 = -km * t0 - cw * t1
            t0, t1 = y0 + h * c0, y1 + h * c1
            d0 = iw * t1
            d1 = -kb * t0 - cw * t1
            y0 = y0 + h / 6 * (a0 + 2 * b0 + 2 * c0 + d0)
            y1 = y1 + h / 6 * (a1 + 2 * b1 + 2 * c1 + d1)
        Phi = np.stack([y0, y1], axis=1)                         # rows: x, x'; cols: ICs
        return np.linalg.eigvals(Phi)

    # -- signals ----------------------------------------------------------------------
    def first_harmonic(self, coeffs):
        """Amplitude of the first harmonic √(a1² + b1²)."""
        coeffs = np.atleast_2d(coeffs)
        return np.hypot(coeffs[:, 0], coeffs[:, 1])

    def peak(self, coeffs, samples=1024):
        """max |x(θ)| over a period."""
        coeffs = np.atleast_2d(coeffs)
        theta = 2 * np.pi * np.arange(samples) / samples
        kt = np.outer(theta, self.orders)
        basis = np.empty((samples, self.size))
        basis[:, 0::2] = np.cos(kt)
        basis[:, 1::2] = np.sin(kt)
        return np.max(np.abs(coeffs @ basis.T), axis=1)

    def mean_square_rate(self, coeffs, lam):
        """Mean of x'(τ)² over a period, ½ Σ (kω)² (a_k² + b_k²) (Parseval)."""
        coeffs = np.atleast_2d(coeffs)
        omega = np.atleast_1d(self.osc.omega(lam))
        k2 = np.repeat(self.orders.astype(float) ** 2, 2)
        return 0.5 * omega**2 * np.sum(k2 * coeffs**2, axis=1)

    def signal(self, coeffs, theta):
        """x(θ) and dx/dθ at phases ``theta`` for one coefficient vector."""
        kt = np.outer(np.atleast_1d(theta), self.orders)
        a, b = coeffs[0::2], coeffs[1::2]
        x = np.cos(kt) @ a + np.sin(kt) @ b
        dx = (-np.sin(kt) * self.orders) @ a + (np.cos(kt) * self.orders) @ b
        return x, dx


def fold_points(points, tol=1e-4):
    """λ at the turning points of a branch (sign change of dλ/ds), refined quadratically."""
    lam = points[:, -1]
    s = np.r_[0, np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))]
    dl = np.diff(lam)
    folds = []
    for i in np.nonzero(dl[:-1] * dl[1:] < 0)[0]:
        j = i + 1                                  # extremum of λ near point j
        ss, ll = s[j - 1:j + 2], lam[j - 1:j + 2]
        p = np.polyfit(ss - ss[1], ll, 2)
        folds.append(p[2] - p[1] ** 2 / (4 * p[0]) if p[0] != 0 else ll[1])
    return _merge_close(np.array(folds), tol)


def _merge_close(folds, tol):
    """Drop wiggles: a run of turning points closer than ``tol`` (relative) counts once
    if the run has odd length (one real fold) and not at all if even (a numerical kink,
    e.g. at grazing of a non-smooth spring)."""
    out = []
    i = 0
    while i < len(folds):
        j = i
        while j + 1 < len(folds) and abs(folds[j + 1] - folds[j]) <= tol * (1 + abs(folds[j])):
            j += 1
        if (j - i) % 2 == 0:
            out.append(float(np.median(folds[i:j + 1])))
        i = j + 1
    return np.array(out)


def sweep_from_branch(hb: HarmonicBalance, branch: Branch, grid, direction: str):
    """Steady states met by a slow sweep of λ over ``grid``, from a continued branch.

    The sweep stays on the stable run of the branch it is on and jumps, when that run
    ends (a turning point), to the next stable run that covers the current λ (in branch
    order for ``"up"``, reverse order for ``"down"``). Each point is a Newton solve.

    Returns
    -------
    coeffs : ndarray (len(grid), 2H)
    jumps : list of float
        λ of the first grid point after each jump.
    """
    grid = np.asarray(grid, dtype=float)
    runs = _stable_runs(branch)
    if direction == "down":
        runs = runs[::-1]
        order = np.argsort(-grid, kind="stable")
    else:
        order = np.argsort(grid, kind="stable")
    guesses = np.zeros((len(grid), hb.size))
    jumps = []
    r = 0
    for idx in order:
        lam = grid[idx]
        lo, hi = runs[r][0].min(), runs[r][0].max()
        if not (lo - 1e-12 <= lam <= hi + 1e-12):
            nxt = next((q for q in range(r + 1, len(runs))
                        if runs[q][0].min() - 1e-12 <= lam <= runs[q][0].max() + 1e-12), None)
            if nxt is not None:
                r = nxt
                jumps.append(lam)
        lam_run, X_run = runs[r]
        srt = np.argsort(lam_run)
        ls, Xs = lam_run[srt], X_run[srt]
        j = int(np.clip(np.searchsorted(ls, lam), 1, len(ls) - 1))
        wgt = np.clip((lam - ls[j - 1]) / (ls[j] - ls[j - 1]), 0.0, 1.0)
        guesses[idx] = (1 - wgt) * Xs[j - 1] + wgt * Xs[j]
    out, ok = hb.solve_many(grid, guesses)
    out[~ok] = guesses[~ok]
    return out, jumps


def _stable_runs(branch: Branch):
    """Contiguous stable pieces of a branch as (λ, coefficients) pairs, in branch order."""
    runs = []
    st = branch.stable
    i = 0
    while i < len(st):
        if st[i]:
            j = i
            while j + 1 < len(st) and st[j + 1]:
                j += 1
            if j > i:
                runs.append((branch.parameter[i:j + 1], branch.coefficients[i:j + 1]))
            i = j + 1
        else:
            i += 1
    return runs
