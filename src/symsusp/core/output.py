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

from symsusp.core.errors import InputError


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


FIGURE_FORMATS = ("png", "svg", "pdf")
"""File extensions a figure can be written as (matplotlib's vector and raster formats)."""


def _cannot_write(parameter, path, exc: OSError) -> InputError:
    reason = exc.strerror or type(exc).__name__
    return InputError(parameter=parameter, value=str(path),
                      detail=f"cannot be written: {reason}")


def check_output_path(path, parameter: str = "--out", formats=None, directory=False) -> Path:
    """Refuse an output path that cannot be written, before any work is done.

    Checks, without writing anything: the extension (when ``formats`` is given), the
    length of each name (the file system's limit), that the path is not an existing
    directory (or, with ``directory=True``, not an existing file), and that its nearest
    existing ancestor is a writable directory (not a regular file).

    Parameters
    ----------
    path : str or os.PathLike
        The file (or, with ``directory=True``, the folder) to be written.
    parameter : str
        Name for the message (the CLI flag, e.g. ``--out``).
    formats : sequence of str, optional
        Allowed extensions without the dot (e.g. :data:`FIGURE_FORMATS`).
    directory : bool
        ``path`` is a folder to be created or filled.

    Raises
    ------
    InputError
        Naming ``parameter``, the path and what is wrong.
    """
    path = Path(path)
    text = str(path)
    if not text or text.strip() == "":
        raise InputError(parameter=parameter, value=text, detail="is an empty path")
    if formats is not None:
        ext = path.suffix.lower().lstrip(".")
        if ext not in formats:
            raise InputError(parameter=parameter, value=text,
                             detail=f"has the extension {('.' + ext) if ext else '(none)'}, "
                                    f"which is not one of "
                                    f"{', '.join('.' + f for f in formats)}")
    name_max = 255
    try:
        name_max = os.pathconf(".", "PC_NAME_MAX")
    except (OSError, ValueError):
        pass
    for part in path.parts:
        if len(os.fsencode(part)) > name_max:
            raise InputError(parameter=parameter, value=text,
                             detail=f"cannot be written: a name is {len(os.fsencode(part))} "
                                    f"bytes long; the file system allows {name_max}")
    ancestor = path if directory and path.exists() else path.parent
    while not ancestor.exists() and ancestor != ancestor.parent:
        ancestor = ancestor.parent
    if path.is_dir() and not directory:
        raise InputError(parameter=parameter, value=text,
                         detail="cannot be written: it is an existing directory")
    _require_regular_or_new(path, parameter)
    if directory and path.exists() and not path.is_dir():
        raise InputError(parameter=parameter, value=text,
                         detail="cannot be written: it is an existing file, not a directory")
    if ancestor.exists() and not ancestor.is_dir():
        raise InputError(parameter=parameter, value=text,
                         detail=f"cannot be written: {str(ancestor)!r} is a file, "
                                "not a directory")
    if ancestor.exists() and not os.access(ancestor, os.W_OK | os.X_OK):
        raise InputError(parameter=parameter, value=text,
                         detail=f"cannot be written: the directory {str(ancestor)!r} is "
                                "not writable")
    return path


def _require_regular_or_new(path: Path, parameter: str) -> None:
    """Refuse to replace what is not a regular file (a FIFO, a device, a socket): renaming
    a finished file onto it would turn it into one."""
    try:
        exists = path.exists() or path.is_symlink()
    except OSError:
        return
    if exists and not (path.is_file() or path.is_dir()):     # folders: the callers' checks
        raise InputError(parameter=parameter, value=str(path),
                         detail="cannot be written: it is not a regular file (a FIFO, a "
                                "device, a socket or a dangling link), which symsusp does not "
                                "replace")


@contextmanager
def atomic_path(path, parameter: str = "out"):
    """Yield a temporary path beside ``path``; rename it to ``path`` only on success.

    Nothing is left behind when the body raises: no partial output file. The temporary
    name keeps the extension of ``path`` (writers that choose the format from it work).
    An operating-system error while creating the folder, the temporary file or the
    rename (or one the body raises on the temporary file) becomes an
    :class:`~symsusp.core.errors.InputError` naming ``path`` and the reason.

    Parameters
    ----------
    path : str or os.PathLike
        The file to write.
    parameter : str
        Name for error messages (the CLI maps ``out`` to ``--out``).
    """
    path = Path(path)
    _require_regular_or_new(path, parameter)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.stem[:100]}-", suffix=path.suffix[:50],
                                   dir=path.parent)
    except OSError as exc:
        raise _cannot_write(parameter, path, exc) from None
    os.close(fd)
    try:
        try:
            yield Path(tmp)
        except OSError as exc:
            if exc.filename is not None and str(exc.filename) == str(tmp):
                raise _cannot_write(parameter, path, exc) from None
            raise
        try:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the file normal modes
            os.replace(tmp, path)
        except OSError as exc:
            raise _cannot_write(parameter, path, exc) from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def progress(message: str, quiet: bool = False) -> None:
    """One line of progress on stderr (silenced by ``--quiet``)."""
    if not quiet:
        print(message, file=sys.stderr, flush=True)
