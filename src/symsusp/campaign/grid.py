"""The runs of a campaign: grid points × replicates, their batches and seeds.

Runs are numbered in one canonical order — grid parameters by name, each parameter's
values sorted, the last parameter fastest, then the replicate — so run ``i`` and batch
``b`` (runs ``b·batch … (b+1)·batch - 1``) mean the same thing on every machine.

A run's seed depends only on the campaign seed, the run's grid coordinates and its
replicate number (:func:`run_seed`): NumPy's :class:`~numpy.random.SeedSequence` with the
campaign seed as entropy and, as spawn key, the first 128 bits of the SHA-256 of the
coordinates' canonical JSON plus the replicate. Adding a value to the grid or reordering
it does not change the seeds of the other runs, and no worker count, task order or
Python hash seed enters.
"""

from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np

from symsusp.campaign.spec import canonical_json, run_count


@dataclass(frozen=True)
class Run:
    """One run: its number, grid coordinates, replicate and seed."""

    index: int
    coordinates: dict
    replicate: int
    seed: int


def coordinate_key(coordinates: dict) -> tuple:
    """Four 32-bit words of the SHA-256 of the coordinates' canonical JSON."""
    digest = hashlib.sha256(canonical_json(coordinates).encode("ascii")).digest()
    return tuple(int.from_bytes(digest[4 * i:4 * i + 4], "little") for i in range(4))


def run_seed(campaign_seed: int, coordinates: dict, replicate: int) -> int:
    """The seed (0 ≤ seed < 2³²) of one run.

    32 bits because the road generators take seeds in that range
    (:data:`symsusp.core.limits.SEED`): two of n runs share a seed with probability
    ≈ n²/2³³ (10⁻⁶ for the replicates of one grid point with n = 100; such a pair draws the
    same random phases).

    Parameters
    ----------
    campaign_seed : int
        ``campaign.seed`` (≥ 0).
    coordinates : dict
        The run's grid values {parameter: value} (canonical: floats and strings).
    replicate : int
        Replicate number, 0-based.
    """
    sequence = np.random.SeedSequence(entropy=campaign_seed,
                                      spawn_key=coordinate_key(coordinates) + (replicate,))
    return int(sequence.generate_state(1, np.uint32)[0])


def batch_count(spec: dict) -> int:
    """Number of tasks: ⌈runs / batch⌉."""
    return math.ceil(run_count(spec) / spec["batch"])


def run_at(spec: dict, index: int) -> Run:
    """Run number ``index`` (mixed-radix decoding of the canonical order, O(grid keys))."""
    point, replicate = divmod(index, spec["replicates"])
    coordinates = {}
    for key in reversed(list(spec["grid"])):
        values = spec["grid"][key]
        point, j = divmod(point, len(values))
        coordinates[key] = values[j]
    coordinates = {key: coordinates[key] for key in spec["grid"]}
    return Run(index, coordinates, replicate, run_seed(spec["seed"], coordinates, replicate))


def batch_runs(spec: dict, batch: int) -> list[Run]:
    """The runs of task ``batch`` (0-based)."""
    start = batch * spec["batch"]
    stop = min(run_count(spec), start + spec["batch"])
    return [run_at(spec, i) for i in range(start, stop)]


__all__ = ["Run", "batch_count", "batch_runs", "coordinate_key", "run_at", "run_seed"]
