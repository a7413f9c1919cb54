"""Benchmarks: each ``bench/<topic>.py`` defines ``run(quiet) -> dict`` of entries."""
