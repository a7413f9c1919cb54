"""Figures: each module draws the results of the analysis of the same name."""
