"""Figures of measured roads: the PSD against the ISO 8608 classes, the IRI along the road.

pyplot is imported lazily with the Agg backend (``import symsusp`` stays fast).
"""

from __future__ import annotations

import numpy as np

from symsusp.roads import iso8608


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(fig, path):
    fig.tight_layout()
    suffix = str(path).rsplit(".", 1)[-1].lower() if "." in str(path) else "svg"
    fig.savefig(path, format=suffix)
    _plt().close(fig)


def classification_plot(result, path, title: str = ""):
    """Measured PSD (Welch and third-octave averages) against the ISO 8608 class bands.

    Parameters
    ----------
    result : symsusp.roads.classify.Classification
    path : str or Path
        Output file (.svg, .png, .pdf).
    title : str
        Figure title (e.g. the file name).
    """
    fig, ax = _plt().subplots(figsize=(7, 5))
    classification_axes(result, ax, title)
    _save(fig, path)


def classification_axes(result, ax=None, title: str = ""):
    """:func:`classification_plot` on ``ax`` (a new figure if None); returns ax."""
    if ax is None:
        _, ax = _plt().subplots(figsize=(7, 5))
    n_lo, n_hi = iso8608.VALID_SPATIAL_BAND
    n = np.geomspace(n_lo, n_hi, 100)
    names = list(iso8608.ROAD_CLASSES)
    for i, name in enumerate(names):
        mean = iso8608.ROAD_CLASSES[name]
        ax.loglog(n, iso8608.spatial_psd(n, mean / 2), color="0.75", lw=0.8)
        ax.text(n_hi * 1.05, float(iso8608.spatial_psd(n_hi, mean)), name, va="center",
                fontsize=9, color="0.4")
    ax.loglog(n, iso8608.spatial_psd(n, iso8608.ROAD_CLASSES["H"] * 2), color="0.75", lw=0.8)
    keep = (result.frequency > 0) & (result.frequency <= n_hi * 2)
    ax.loglog(result.frequency[keep], result.psd[keep], color="tab:blue", lw=0.6, alpha=0.6,
              label="Welch estimate")
    ax.loglog(result.band_centres, result.band_psd, "o", color="tab:blue", ms=4,
              label="third-octave averages")
    lo, hi = result.band
    fit_n = np.geomspace(lo, hi, 50)
    ax.loglog(fit_n, result.roughness * (fit_n / iso8608.REFERENCE_SPATIAL_FREQUENCY)
              ** (-result.waviness), color="tab:red",
              label=f"fit: G_d(n0) = {result.roughness:.3g} m³, w = {result.waviness:.2f} "
                    f"(class {result.road_class})")
    ax.axvspan(lo, hi, color="tab:red", alpha=0.05)
    ax.set_xlabel("spatial frequency n, cycle/m")
    ax.set_ylabel("displacement PSD G_d(n), m³")
    ax.set_xlim(n_lo * 0.8, n_hi * 1.4)
    ax.set_ylim(min(float(np.min(result.band_psd)), float(iso8608.spatial_psd(n_hi, 8e-6)))
                / 10, max(float(np.max(result.band_psd)),
                          float(iso8608.spatial_psd(n_lo, 2 * iso8608.ROAD_CLASSES["H"]))) * 10)
    ax.set_title(title or "ISO 8608 classification")
    ax.legend(fontsize=8, loc="lower left")
    return ax


def iri_plot(result, path, title: str = ""):
    """IRI along the distance: segment values as steps and the whole-profile value.

    Parameters
    ----------
    result : symsusp.roads.iri.IRIResult
    path : str or Path
        Output file (.svg, .png, .pdf).
    title : str
        Figure title.
    """
    fig, ax = _plt().subplots(figsize=(8, 4))
    iri_axes(result, ax, title)
    _save(fig, path)


def iri_axes(result, ax=None, title: str = ""):
    """:func:`iri_plot` on ``ax`` (a new figure if None); returns ax."""
    if ax is None:
        _, ax = _plt().subplots(figsize=(8, 4))
    window = max(1, int(round(result.position.size / 2000)))
    rs = 1000.0 * result.rectified_slope
    kernel = np.ones(window) / window
    ax.plot(result.position[window - 1:], np.convolve(rs, kernel, "valid"), color="0.7",
            lw=0.5, label="rectified slope (averaged)")
    for seg in result.segments:
        ax.plot([seg["start_m"], seg["end_m"]], [seg["iri"], seg["iri"]], color="tab:blue",
                lw=2)
    ax.axhline(result.iri, color="tab:red", lw=1, label=f"whole profile: {result.iri:.3g} m/km")
    ax.plot([], [], color="tab:blue", lw=2, label="segments")
    ax.set_xlabel("distance, m")
    ax.set_ylabel("IRI, m/km")
    ax.set_title(title or "International Roughness Index (ASTM E1926)")
    ax.legend(fontsize=8)
    return ax


_PATH_LABELS = {"fitted_in_band": "fitted PSD in band", "measured_psd": "measured PSD",
                "time_domain": "time domain"}
_METRIC_LABELS = {"rms_a": "RMS a_w", "E_P": "E_P", "E_zdot2": "E[ż²]",
                  "rms_relative_displacement": "RMS z"}


def comparison_axes(comparison, ax=None):
    """The band-limited paths of a :class:`symsusp.roads.measured.PathComparison` over
    the closed form's value (1), metric by metric, as grouped bars; returns ax."""
    if ax is None:
        _, ax = _plt().subplots(figsize=(7, 4))
    x = np.arange(len(_METRIC_LABELS))
    width = 0.8 / len(_PATH_LABELS)
    closed = comparison.closed_form
    for i, (path, label) in enumerate(_PATH_LABELS.items()):
        metrics = getattr(comparison, path)
        ratios = [getattr(metrics, m) / getattr(closed, m) for m in _METRIC_LABELS]
        ax.bar(x + (i - (len(_PATH_LABELS) - 1) / 2) * width, ratios, width, label=label)
    ax.axhline(1.0, color="k", lw=0.8, label="closed form (fitted w = 2 PSD)")
    ax.set_xticks(x, list(_METRIC_LABELS.values()))
    ax.set_ylabel("ratio to the closed form, 1")
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=8)
    return ax


__all__ = ["classification_axes", "classification_plot", "comparison_axes", "iri_axes",
           "iri_plot"]
