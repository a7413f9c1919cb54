"""ISO 8608 stochastic roads (thesis Ch. 4): spectral integrals, expected metrics, optima."""
