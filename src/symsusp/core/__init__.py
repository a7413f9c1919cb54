"""Parameters, errors, units and output shared by every layer."""
