"""Suspension models: equations of motion, parameters, road input and outputs.

Each module here states one linear model in SymPy (see :mod:`derivations.models.base`);
the engine in :mod:`derivations.linear` derives every analysis from it.
"""
