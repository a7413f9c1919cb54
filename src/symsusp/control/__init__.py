"""Control strategies in the time domain (thesis Ch. 6): laws, excitations and the
sampled-data engine."""
