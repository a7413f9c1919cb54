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
        self.forcing = np.zeros(self.size)
        self.forcing[0] = oscillator.forcing_cos
        self.forcing[1] = oscillator.forcing_sin

    # -- residual ---------------------------------------------------------------------
    def _linear(self, omega):
        """Block matrix of x'' + c x' on the coefficients and its ω-derivative."""
        n = self.size
        L = np.zeros((n, n))
        dL = np.zeros((n, n))
        c = self.osc.damping
        for i, k in enumerate(self.orders):
            j = 2 * i
            L[j, j] = L[j + 1, j + 1] = -(k * omega) ** 2
            dL[j, j] = dL[j + 1, j + 1] = -2 * k * k * omega
            L[j, j + 1] = c * k * omega
            L[j + 1, j] = -c * k * omega
            dL[j, j + 1] = c * k
            dL[j + 1, j] = -c * k
        return L, dL

    def residual(self, coeffs, lam):
        """Residual R(X, λ) and the Jacobians ∂R/∂X, ∂R/∂λ."""
        omega = float(self.osc.omega(lam))
        L, dL = self._linear(omega)
        x = self.basis @ coeffs
        G = self.projection @ self.osc.restoring(x)
        dG = self.projection @ (self.osc.stiffness(x)[:, None] * self.basis)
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
    def floquet(self, coeffs, lam, steps=1200):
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
        kx = self.osc.stiffness(x)
        M = len(omega)
        Phi = np.zeros((M, 2, 2))
        Phi[:, 0, 0] = Phi[:, 1, 1] = 1.0
        inv_w = (1.0 / omega)[:, None, None]

        def apply(i, P):
            A = np.zeros((M, 2, 2))
            A[:, 0, 1] = 1.0
            A[:, 1, 0] = -kx[:, i]
            A[:, 1, 1] = -c
            return inv_w * (A @ P)
        for s in range(steps):
            i = 2 * s
            k1 = apply(i, Phi)
            k2 = apply(i + 1, Phi + h / 2 * k1)
            k3 = apply(i + 1, Phi + h / 2 * k2)
            k4 = apply(i + 2, Phi + h * k3)
            Phi = Phi + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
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
    out = np.zeros((len(grid), hb.size))
    jumps = []
    r = 0
    for idx in order:
        lam = grid[idx]
        while True:
            lo, hi = runs[r][0].min(), runs[r][0].max()
            if lo - 1e-12 <= lam <= hi + 1e-12:
                break
            nxt = next((q for q in range(r + 1, len(runs))
                        if runs[q][0].min() - 1e-12 <= lam <= runs[q][0].max() + 1e-12), None)
            if nxt is None:
                break
            r = nxt
            jumps.append(lam)
            break
        lam_run, X_run = runs[r]
        srt = np.argsort(lam_run)
        guess = np.array([np.interp(lam, lam_run[srt], X_run[srt, j]) for j in range(hb.size)])
        X, ok = hb.solve(lam, guess)
        out[idx] = X if ok else guess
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
