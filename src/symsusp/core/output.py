"""Output at the CLI edge: JSON or a readable table, and files written atomically."""

from __future__ import annotations

import json
import math
import os
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

import numpy as np


def to_jsonable(obj):
    """Convert NumPy scalars/arrays (recursively) to plain Python; NaN/inf become None."""
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, (np.floating, float)):
        value = float(obj)
        return value if math.isfinite(value) else None
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def emit(result: dict, as_json: bool, table=None, stream=None) -> None:
    """Print ``result`` as JSON, or ``table`` (rows of (label, value, unit)) as text."""
    stream = stream or sys.stdout
    if as_json:
        json.dump(to_jsonable(result), stream, indent=2, sort_keys=False)
        stream.write("\n")
        return
    rows = table if table is not None else [(k, v, "") for k, v in result.items()
                                            if not isinstance(v, (dict, list))]
    width = max((len(str(r[0])) for r in rows), default=0)
    for label, value, unit in rows:
        if isinstance(value, (float, np.floating)):
            text = f"{float(value):.6g}"
        elif value is None:
            text = "—"
        else:
            text = str(value)
        stream.write(f"{label:<{width}}  {text} {unit}".rstrip() + "\n")


@contextmanager
def atomic_path(path):
    """Yield a temporary path beside ``path``; rename it to ``path`` only on success.

    Nothing is left behind when the body raises: no partial output file.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}-", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the file normal modes
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def progress(message: str, quiet: bool = False) -> None:
    """One line of progress on stderr (silenced by ``--quiet``)."""
    if not quiet:
        print(message, file=sys.stderr, flush=True)
