"""
A hardening spring widens the band
==================================

The frequency response of the scaled Duffing oscillator of thesis Ch. 5 (eq. 94) by the
method of multiple scales (eq. 114): the curve bends to higher detuning ``σ``, and
between the two folds (det J = 0, eq. 122) two stable amplitudes coexist.
"""

import matplotlib.pyplot as plt

from symsusp.nonlinear.duffing import DuffingParameters, mms_curve, mms_folds

p = DuffingParameters(epsilon=0.1, mu=1.51, forcing=19.1, cubic_stiffness=1.1)
curve = mms_curve(p)
folds = mms_folds(p)

fig, ax = plt.subplots(figsize=(6, 3.5), layout="constrained")
stable = curve.stable
ax.plot(curve.sigma[stable], curve.a[stable], ".", ms=2, label="stable")
ax.plot(curve.sigma[~stable], curve.a[~stable], ".", ms=2, color="C3", label="unstable")
for s in folds:
    ax.axvline(s, color="0.6", lw=0.8)
ax.set(xlabel="detuning σ", ylabel="amplitude a")
ax.legend()
print("folds at σ =", ", ".join(f"{s:.2f}" for s in folds))
