"""Campaigns at scale: a Cartesian grid of runs on Dask, written to a Parquet dataset.

* :mod:`symsusp.campaign.spec` — the TOML spec, its validation and canonical hash;
* :mod:`symsusp.campaign.grid` — the runs of a spec, their batches and per-run seeds;
* :mod:`symsusp.campaign.tasks` — one batch of runs of an analysis (control, stochastic,
  harmonic) as metric rows;
* :mod:`symsusp.campaign.dataset` — the Parquet dataset ``DIR/results.parquet``
  (one file per batch, written atomically) and the stored spec;
* :mod:`symsusp.campaign.execute` — running the missing batches on ``dask.distributed``;
* :mod:`symsusp.campaign.report` — summary table and distribution plots from a dataset.

Dask and pyarrow come with the ``campaign`` extra (``pip install 'symsusp[campaign]'``).
"""
