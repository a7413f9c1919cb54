"""Figures: each module draws the results of the analysis of the same name.

Every figure file is written through :func:`save_figure`: to a temporary name in the
target folder, renamed into place once complete (an interrupted run leaves no partial
file).
"""

from __future__ import annotations

from pathlib import Path


def pyplot():
    """matplotlib.pyplot with the Agg backend (imported on first use)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def figure_format(path) -> str:
    """The figure format from the file extension (``svg`` when there is none)."""
    suffix = Path(path).suffix.lower().lstrip(".")
    return suffix or "svg"


def save_figure(fig, path, tight: bool = False, **savefig_kwargs) -> Path:
    """Write ``fig`` to ``path`` atomically (format from the suffix) and close it."""
    from symsusp.core.output import atomic_path
    plt = pyplot()
    try:
        if tight:
            fig.tight_layout()
        with atomic_path(path) as tmp:
            fig.savefig(tmp, format=figure_format(path), **savefig_kwargs)
    finally:
        plt.close(fig)
    return Path(path)
