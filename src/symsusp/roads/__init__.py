"""Road profiles: ISO 8608 spectra and road generation in time and distance."""
