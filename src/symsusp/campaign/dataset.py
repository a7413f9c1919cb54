"""The campaign folder: the stored spec and the Parquet dataset of results.

Layout of ``DIR``::

    DIR/campaign.json                  canonical spec and its SHA-256 (what DIR holds)
    DIR/results.parquet/               a Parquet dataset (a folder), one file per task:
    DIR/results.parquet/batch-0000000.parquet
    ...

Each batch file is written to a hidden temporary name in the dataset folder and renamed
(:func:`symsusp.core.output.atomic_path`): a batch is either complete or absent, so a
campaign interrupted at any point loses only the tasks that were running, and a task run
twice (a worker presumed dead) replaces its file with identical rows. Readers of the
dataset (``pyarrow.parquet.read_table(DIR / "results.parquet")``, Dask, DuckDB, Spark)
skip the hidden temporaries.
"""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

from symsusp.campaign.spec import canonical_json, spec_hash
from symsusp.core.errors import InputError
from symsusp.core.output import atomic_path

DATASET = "results.parquet"
SPEC_FILE = "campaign.json"
_BATCH = re.compile(r"^batch-(\d+)\.parquet$")


def dataset_path(out) -> Path:
    """``DIR/results.parquet`` (the dataset folder)."""
    return Path(out) / DATASET


def batch_path(out, batch: int) -> Path:
    """The file of task ``batch`` in the dataset folder."""
    return dataset_path(out) / f"batch-{batch:07d}.parquet"


def completed(out) -> set[int]:
    """Numbers of the batches whose file is in the dataset (each one complete)."""
    folder = dataset_path(out)
    if not folder.is_dir():
        return set()
    return {int(m.group(1)) for p in folder.iterdir() if (m := _BATCH.match(p.name))}


def stored_spec(out) -> dict | None:
    """The ``campaign.json`` of ``DIR`` ({"hash", "spec"}), or None."""
    path = Path(out) / SPEC_FILE
    if not path.exists():
        return None
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise InputError(f"--out {str(out)!r}: {SPEC_FILE} is not valid JSON ({exc}); "
                         "remove DIR or rerun with --force") from None


def prepare(out, spec: dict, force: bool = False) -> set[int]:
    """Make ``DIR`` hold ``spec``; return the batches already computed for it.

    A folder that holds another campaign (a different spec hash), or results without a
    spec, is refused unless ``force``, which discards its results. Temporaries left by
    tasks that were killed are removed.

    Raises
    ------
    InputError
        ``DIR`` holds results of a different spec and ``force`` is False.
    """
    out = Path(out)
    digest = spec_hash(spec)
    old = stored_spec(out)
    folder = dataset_path(out)
    if old is not None and old.get("hash") != digest or old is None and folder.exists():
        if not force:
            what = (f"results of campaign {old['spec'].get('name')!r} (spec hash "
                    f"{str(old.get('hash'))[:12]}, this spec {digest[:12]})") if old \
                else f"a {DATASET} without {SPEC_FILE}"
            raise InputError(f"--out {str(out)!r} holds {what}: the spec changed; rerun "
                             "with --force to discard those results, or use another --out")
        if folder.exists():
            shutil.rmtree(folder)
        old = None
    folder.mkdir(parents=True, exist_ok=True)
    for stale in folder.glob(".batch-*"):
        stale.unlink(missing_ok=True)
    if old is None:
        with atomic_path(out / SPEC_FILE) as tmp:
            from symsusp import __version__
            tmp.write_text(canonical_json({"hash": digest, "spec": spec,
                                           "symsusp_version": __version__}) + "\n",
                           encoding="utf-8")
    return completed(out)


def write_batch(out, batch: int, table) -> Path:
    """Write ``table`` as the file of task ``batch`` (atomically); return its path."""
    import pyarrow.parquet as pq
    path = batch_path(out, batch)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp)
    return path


def read_results(out):
    """The whole dataset of ``DIR`` as one :class:`pyarrow.Table`, sorted by run number.

    Raises
    ------
    InputError
        ``DIR`` holds no campaign results.
    """
    import pyarrow.parquet as pq
    folder = dataset_path(out)
    if not completed(out):
        raise InputError(f"DIR = {str(out)!r} holds no campaign results "
                         f"({DATASET}/batch-*.parquet); run `symsusp campaign run` first")
    return pq.read_table(folder).sort_by("run")


__all__ = ["DATASET", "SPEC_FILE", "batch_path", "completed", "dataset_path", "prepare",
           "read_results", "stored_spec", "write_batch"]
