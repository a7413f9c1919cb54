"""
Comfort and power over a harmonic band
======================================

Band indices of thesis Ch. 3 over 2–9 Hz on the default rig: the RMS acceleration
transmissibility ``RMS_a`` (eq. 25, lower is more comfortable) and the average power
transmissibility ``AVG_p`` (eq. 34) against the electrical damping. Both are integrated
exactly from the derived closed forms.
"""

import matplotlib.pyplot as plt
import numpy as np

from symsusp.core.rig import DEFAULT_RIG as rig
from symsusp.harmonic.analysis import band_indices

c = np.linspace(20.0, 0.95 * rig.maximum_damping, 400)        # N·s/m
ind = band_indices(rig, electrical_damping=c, f_low=2.0, f_high=9.0)

best_comfort = c[np.argmin(ind.rms_a)]
best_power = c[np.argmax(ind.avg_p)]

fig, ax1 = plt.subplots(figsize=(6, 3.5), layout="constrained")
ax1.plot(c, ind.rms_a, color="C0")
ax1.set(xlabel="electrical damping $c$ (N·s/m)", ylabel="$RMS_a$ (1/s²)")
ax2 = ax1.twinx()
ax2.plot(c, ind.avg_p, color="C1")
ax2.set_ylabel("$AVG_p$ (W/m²)", color="C1")
ax1.axvline(best_comfort, color="C0", ls=":")
ax2.axvline(best_power, color="C1", ls=":")
print(f"most comfortable at c = {best_comfort:.0f} N·s/m, most power at c = {best_power:.0f} N·s/m")
