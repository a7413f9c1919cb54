"""
Electrical damping from the load resistance
===========================================

The damper's electrical damping ``c`` (thesis eq. 14) and the damping ratio of the rig
(eq. 18) as the load resistance on the DC machine goes from an open circuit to a short
circuit, from the generated kernels of ``make derive``.
"""

import matplotlib.pyplot as plt
import numpy as np

from symsusp.core.rig import DEFAULT_RIG as rig
from symsusp.generated import damper

R_load = np.geomspace(1.0, 1000.0, 200)                       # Ω
c = rig.call(damper.electrical_damping, load_resistance=R_load)  # N·s/m
eq = rig.call(damper.equivalent_parameters, electrical_damping=c, inertance=rig.inertance)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.5), layout="constrained")
ax1.loglog(R_load, c)
ax1.set(xlabel="load resistance $R_{load}$ (Ω)", ylabel="electrical damping $c$ (N·s/m)")
ax2.semilogx(R_load, eq.damping_ratio)
ax2.axhline(1.0, color="0.6", lw=0.8)
ax2.set(xlabel="load resistance $R_{load}$ (Ω)", ylabel="damping ratio $\\zeta_{eq}$")
print(f"c from {c.min():.0f} to {c.max():.0f} N·s/m; critical damping near "
      f"{R_load[np.argmin(abs(eq.damping_ratio - 1))]:.1f} Ω")
