"""Independent numerical references used by tests and the validation report (quadrature,
Lyapunov, time integration)."""
