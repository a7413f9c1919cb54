"""Install as users do: build the wheel, install it into a fresh venv outside the clone.

The wheel tests are slow (a wheel build and an install into a fresh venv, ~8 s of CPU)
and need the package index for the build backend and the dependencies, so they run only
where ``CI`` or ``SYMSUSP_WHEEL_TEST`` is set (``.ci/run`` runs with ``CI=true``);
locally: ``SYMSUSP_WHEEL_TEST=1 pytest tests/test_wheel.py``. The shadowing check of the
running install is fast and always runs.
"""

import json
import os
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

needs_wheel = pytest.mark.skipif(
    not (os.environ.get("CI") or os.environ.get("SYMSUSP_WHEEL_TEST")),
    reason="wheel install test: set SYMSUSP_WHEEL_TEST=1 (CI sets CI=true)")


def _run(args, cwd, **kw):
    proc = subprocess.run([str(a) for a in args], cwd=cwd, capture_output=True, text=True,
                          timeout=900, **kw)
    assert proc.returncode == 0, f"{args}\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
    return proc


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """(venv bin folder, a working folder that holds a folder named ``symsusp``, wheel)."""
    base = tmp_path_factory.mktemp("wheel")
    _run([sys.executable, "-m", "pip", "wheel", ROOT, "-w", base / "dist", "--no-deps", "-q"],
         cwd=base)
    wheel = next((base / "dist").glob("symsusp-*.whl"))
    # A fresh venv without its own pip (ensurepip took 3 s of CPU): this pip installs the
    # wheel and its dependencies into it (--python, the venv's interpreter and
    # site-packages). --no-compile: byte-compiling NumPy, SciPy and Matplotlib was two
    # thirds of the install's CPU time; they import the same without it.
    venv.create(base / "venv", with_pip=False)
    bindir = base / "venv" / "bin"
    _run([sys.executable, "-m", "pip", "--python", bindir / "python", "install", "-q",
          "--no-compile", wheel], cwd=base)
    # the folder that holds a clone named "symsusp": it must not shadow the installed package
    work = base / "parent"
    (work / "symsusp" / "src" / "symsusp").mkdir(parents=True)
    return bindir, work, wheel


def _clean_env():
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["MPLBACKEND"] = "Agg"
    return env


@needs_wheel
def test_wheel_holds_templates_kernels_and_licence(installed):
    _, _, wheel = installed
    names = zipfile.ZipFile(wheel).namelist()
    for needed in ("symsusp/codegen/templates/kernels.py.j2",
                   "symsusp/report/templates/report.html.j2",
                   "symsusp/generated/damper.py", "symsusp/generated/damper.tex",
                   "symsusp/report/mathml.py"):
        assert needed in names, needed
    assert not any(n.startswith(("src/", "tests/", "derivations/")) for n in names)
    meta = next(n for n in names if n.endswith(".dist-info/METADATA"))
    text = zipfile.ZipFile(wheel).read(meta).decode()
    assert "License-Expression: MIT" in text
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)


@needs_wheel
def test_cli_runs_from_the_venv(installed):
    bindir, work, _ = installed
    version = _run([bindir / "symsusp", "--version"], cwd=work, env=_clean_env())
    assert "0." in version.stdout + version.stderr
    proc = _run([bindir / "symsusp", "damper", "--R-load", "40", "--json"], cwd=work,
                env=_clean_env())
    data = json.loads(proc.stdout)
    assert data  # the numbers themselves are tested in test_cli / test_damper


@needs_wheel
def test_kernels_import_from_the_parent_folder_of_a_clone(installed):
    bindir, work, _ = installed
    code = ("import symsusp, symsusp.generated.damper as d; from symsusp import __version__; "
            "import symsusp.report.latex as L; "
            "print(symsusp.__file__); print(len(L.document()) > 1000)")
    proc = _run([bindir / "python", "-c", code], cwd=work, env=_clean_env())
    path, ok = proc.stdout.split()
    assert "site-packages" in path and ok == "True"
    # and a script run from there (sys.path[0] is the script's folder)
    (work / "use.py").write_text("import symsusp.generated.damper\nprint('ok')\n")
    assert _run([bindir / "python", "use.py"], cwd=work, env=_clean_env()).stdout == "ok\n"


def test_this_install_is_not_shadowed_by_a_folder_named_symsusp(tmp_path):
    """The interpreter running the tests (the editable install of ``make install`` here)
    from the folder that holds a clone named ``symsusp``: the package, not the folder."""
    (tmp_path / "symsusp" / "src").mkdir(parents=True)
    code = "import symsusp, symsusp.generated.damper; print(symsusp.__version__, symsusp.__file__)"
    proc = _run([sys.executable, "-c", code], cwd=tmp_path, env=_clean_env())
    version, path = proc.stdout.split()
    assert version == symsusp_version() and Path(path).parent.name == "symsusp"
    assert not Path(path).is_relative_to(tmp_path)


def symsusp_version():
    from importlib.metadata import version
    return version("symsusp")
