"""Files are read strictly and written only onto regular files (issue 21, item 6): a
profile that is not UTF-8, not a regular file or too large is one line and exit 2 in
every command that reads profiles; an output path that is a FIFO or a device is refused
and left as it was."""

from __future__ import annotations

import os
import stat

import pytest

from symsusp import cli
from symsusp.core.errors import InputError
from symsusp.roads import profile as P

GOOD = "distance_m,elevation_m\n" + "".join(f"{0.05 * i:.2f},0.0\n" for i in range(4000))
ENCODINGS = {"utf16": GOOD.encode("utf-16"), "latin1": GOOD.replace("0.0\n", "0.0\n", 1)
             .encode("utf-8")[:40] + "é".encode("latin-1") + b"\n",
             "binary": bytes(range(256)) * 8}


def _run(capsys, *args):
    code = cli.main([str(a) for a in args])
    _, err = capsys.readouterr()
    return code, err


def _commands(path, tmp_path):
    trace = tmp_path / "trace.csv"
    trace.write_text("time_s,speed_kmh\n0,50\n10,50\n", encoding="utf-8")
    return [("road", "classify", "--profile", path),
            ("road", "iri", "--profile", path),
            ("road", "analyze", "--profile", path, "--speed-kmh", "50"),
            ("trip", "--speed-trace", trace, "--profile", path)]


@pytest.mark.parametrize("kind", list(ENCODINGS))
def test_a_profile_that_is_not_utf8_is_one_line(capsys, tmp_path, kind):
    path = tmp_path / f"{kind}.csv"
    path.write_bytes(ENCODINGS[kind])
    for args in _commands(path, tmp_path):
        code, err = _run(capsys, *args)
        assert code == 2, args
        assert err.count("\n") == 1 and "is not UTF-8 text" in err, (args, err)


def test_a_profile_that_is_a_fifo_is_refused_without_blocking(capsys, tmp_path):
    fifo = tmp_path / "profile.csv"
    os.mkfifo(fifo)
    for args in _commands(fifo, tmp_path):
        code, err = _run(capsys, *args)
        assert code == 2 and "is not a regular file" in err, (args, err)


def test_a_profile_over_the_size_limits_is_refused(monkeypatch, tmp_path):
    path = tmp_path / "long.csv"
    path.write_text(GOOD, encoding="utf-8")
    monkeypatch.setattr(P, "ROAD_SAMPLES", 1000)
    with pytest.raises(InputError, match="4001 lines, more than"):
        P.read_profile(path)
    monkeypatch.setattr(P, "MAX_PROFILE_BYTES", 1000)
    with pytest.raises(InputError, match="bytes, more than the 1000"):
        P.read_profile(path)


@pytest.mark.parametrize("target", ["fifo", "device"])
def test_outputs_onto_a_fifo_or_device_are_refused(capsys, tmp_path, target):
    if target == "fifo":
        path = tmp_path / "road.csv"
        os.mkfifo(path)
    else:
        path = "/dev/null"
    code, err = _run(capsys, "road", "--class", "C", "--speed-kmh", 50, "--duration", 1,
                     "--out", path)
    assert code == 2 and "is not a regular file" in err
    mode = os.stat(path).st_mode
    assert stat.S_ISFIFO(mode) if target == "fifo" else stat.S_ISCHR(mode)
    assert [p.name for p in tmp_path.iterdir()] == (["road.csv"] if target == "fifo" else [])
