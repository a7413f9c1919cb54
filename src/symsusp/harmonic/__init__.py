"""Harmonic base excitation (thesis Ch. 3): frequency responses, band indices, optima."""
