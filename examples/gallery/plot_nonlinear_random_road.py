"""
A nonlinear spring on a random road
===================================

The thesis analyses its Duffing and piecewise springs under harmonic excitation only
(§7.2, future work 2). Here a piecewise spring on the example passenger-car corner meets
an ISO 8608 class C road at 80 km/h: the clearance Δ before the second spring shrinks from
three RMS strokes to none, and the Gaussian-closure linearisation
(:func:`symsusp.nonlinear.random_road.linearise`) is drawn against Monte Carlo
(:func:`symsusp.nonlinear.random_road.monte_carlo`, 95 % intervals). The second spring
costs comfort and buys road holding; the harvested power does not move.
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from symsusp.core.rig import load_rig
from symsusp.models import get_model
from symsusp.nonlinear.random_road import Spring, linearise, monte_carlo
from symsusp.stochastic.analysis import Road

HERE = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()  # the gallery
car = load_rig(HERE.parent / "rigs" / "passenger_car.toml")  # the example corner
model = get_model("quarter-car")
road = Road.from_class("C", 80 / 3.6)
c = float(car.electrical_damping(40.0))                      # N·s/m
design = dict(spring_constant=car.spring_constant, electrical_damping=c, model=model)
sigma = linearise(car, road, Spring("piecewise", gap=1.0, second_stiffness=0.0),
                  **design).rms_relative_displacement       # linear RMS stroke, m

gaps = sigma * np.array([3.0, 2.0, 1.5, 1.0, 0.75, 0.5, 0.25])
lin, mc = [], []
for gap in gaps:
    spring = Spring("piecewise", gap=gap, second_stiffness=2 * car.spring_constant)
    lin.append(linearise(car, road, spring, **design))
    mc.append(monte_carlo(car, road, spring, runs=6, duration=20.0, **design))

fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), layout="constrained")
for ax, key, label in ((axes[0], "rms_a", "RMS body acceleration (m/s²)"),
                       (axes[1], "E_P", "mean harvested power (W)")):
    low = [m.estimates[key] - m.ci95[key][0] for m in mc]
    high = [m.ci95[key][1] - m.estimates[key] for m in mc]
    ax.errorbar(gaps / sigma, [m.estimates[key] for m in mc], yerr=[low, high], fmt="o",
                capsize=3, label="Monte Carlo (95 %)")
    ax.plot(gaps / sigma, [getattr(v, key) for v in lin], "-", label="Gaussian closure")
    ax.set(xlabel="clearance Δ / RMS stroke σ", ylabel=label)
    ax.invert_xaxis()
axes[0].legend()
fig.suptitle(f"piecewise spring, k₂ = 2k beyond Δ; σ = {sigma * 1e3:.1f} mm (class C, "
             "80 km/h)", fontsize=10)
worst = max(abs(v.rms_a / m.estimates["rms_a"] - 1) for v, m in zip(lin, mc))
print(f"k_eq from {lin[0].k_eq:.0f} to {lin[-1].k_eq:.0f} N/m; closure within "
      f"{100 * worst:.1f} % of Monte Carlo in RMS acceleration")
