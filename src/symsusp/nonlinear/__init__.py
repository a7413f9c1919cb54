"""Bandwidth enhancement with nonlinear springs (thesis Ch. 5): Duffing, piecewise-linear
springs and harmonic balance."""
