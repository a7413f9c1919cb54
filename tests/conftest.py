"""Shared test fixtures."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture
def rng():
    """A seeded generator (each test gets the same stream: failures are reproducible)."""
    return np.random.default_rng(20261214)


def run_cli(*args, cwd=None):
    """Run ``python -m symsusp ARGS`` in a subprocess; return CompletedProcess."""
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([sys.executable, "-m", "symsusp", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, env=env, timeout=600)


@pytest.fixture
def cli():
    return run_cli
