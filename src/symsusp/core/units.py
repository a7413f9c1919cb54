"""Physical constants and unit conversions used at more than one place (SI)."""

STANDARD_GRAVITY = 9.80665
"""Standard acceleration of gravity g_n, m/s² (CGPM 1901)."""

KMH_PER_MS = 3.6
"""km/h in one m/s (the CLI's speeds are in km/h, everything below it in m/s)."""
