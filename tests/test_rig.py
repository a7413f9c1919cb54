"""Rig parameters: Table 2.1 default, TOML files, validation at the edge."""

from __future__ import annotations

import math
import subprocess
import sys

import pytest

from symsusp.core.errors import InputError
from symsusp.core.rig import DEFAULT_RIG, Rig


def test_default_is_table_2_1():
    r = DEFAULT_RIG
    assert (r.sprung_mass, r.spring_constant, r.inherent_damping) == (20.0, 25220.0, 234.42)
    assert r.motor_inertia == pytest.approx(120e-7)
    assert r.screw_lead == 0.06 and r.gear_ratio == 12.0


@pytest.mark.parametrize("key, value, needle", [
    ("sprung_mass", 0.0, "sprung_mass = 0"),
    ("sprung_mass", -3.0, "sprung_mass = -3"),
    ("spring_constant", 0.0, "spring_constant = 0"),
    ("spring_constant", -1.0, "spring_constant = -1"),
    ("sprung_mass", math.nan, "sprung_mass = nan"),
    ("spring_constant", math.inf, "spring_constant = inf"),
    ("gearhead_efficiency", 1.2, "gearhead_efficiency = 1.2"),
    ("screw_efficiency", 0.0, "screw_efficiency = 0"),
    ("internal_resistance", -2.0, "internal_resistance = -2"),
    ("inherent_damping", -1.0, "inherent_damping = -1"),
])
def test_bad_parameter_is_named_with_value_and_range(key, value, needle):
    with pytest.raises(InputError) as exc:
        Rig(**{key: value})
    msg = str(exc.value)
    assert needle in msg and "\n" not in msg
    assert "range" in msg or "finite" in msg


def test_k_low_must_be_below_k_high():
    with pytest.raises(InputError, match="spring_constant_low"):
        Rig(spring_constant_low=8e4)


def test_toml_round_trip(tmp_path):
    path = tmp_path / "rig.toml"
    path.write_text("sprung_mass = 25.0\nspring_constant = 30000\n")
    rig = Rig.from_toml(path)
    assert rig.sprung_mass == 25.0 and rig.spring_constant == 30000.0
    assert rig.screw_lead == DEFAULT_RIG.screw_lead


@pytest.mark.parametrize("text, needle", [
    ("spring_rate = 3\n", "unknown key 'spring_rate'"),
    ("sprung_mass = \n", "not valid TOML"),
    ("sprung_mass = 'heavy'\n", "must be a number"),
    ("sprung_mass = true\n", "must be a number"),
    ("screw_efficiency = 1.5\n", "screw_efficiency = 1.5"),
])
def test_bad_toml(tmp_path, text, needle):
    path = tmp_path / "rig.toml"
    path.write_text(text)
    with pytest.raises(InputError, match=needle.replace("(", r"\(")):
        Rig.from_toml(path)


def test_missing_rig_file(tmp_path):
    with pytest.raises(InputError, match="does not exist"):
        Rig.from_toml(tmp_path / "nope.toml")


@pytest.mark.parametrize("args, needle", [
    (["damper", "--R-load", "-5"], "--R-load = -5"),
    (["damper", "--R-load", "nan"], "not a finite number"),
    (["damper", "--R-load", "inf"], "not a finite number"),
    (["damper", "--R-load", "abc"], "not a number"),
    (["damper", "--R-load", "40", "--rig", "MISSING.toml"], "does not exist"),
])
def test_cli_errors_are_one_line_exit_2(cli, args, needle):
    proc = cli(*args)
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr


def test_cli_bad_rig_key(cli, tmp_path):
    path = tmp_path / "rig.toml"
    path.write_text("mass = 20\n")
    proc = cli("damper", "--R-load", "40", "--rig", path)
    assert proc.returncode == 2 and "unknown key 'mass'" in proc.stderr


def test_import_does_not_import_sympy():
    code = ("import sys, importlib, pkgutil, symsusp, symsusp.core.rig, symsusp.cli;"
            "import symsusp.generated as g;"
            "[importlib.import_module('symsusp.generated.' + m.name) "
            " for m in pkgutil.iter_modules(g.__path__)];"
            "symsusp.cli.build_parser();"
            "print('sympy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_cli_errors_name_the_flag_not_the_api_parameter(cli):
    proc = cli("harmonic", "--R-load", "40", "--f-low", "9", "--f-high", "2")
    assert proc.returncode == 2
    assert proc.stderr.startswith("symsusp: error: --f-high = 2 ")


def test_misspelt_names_are_refused_with_a_suggestion(tmp_path):
    from symsusp.generated import damper
    with pytest.raises(InputError, match=r"gear_ratoi is not an argument of "
                       r"electrical_damping \(did you mean 'gear_ratio'\?\)"):
        DEFAULT_RIG.call(damper.electrical_damping, gear_ratoi=20)
    path = tmp_path / "typo.toml"
    path.write_text("gear_ratoi = 20\n", encoding="utf-8")
    with pytest.raises(InputError) as info:
        Rig.from_toml(path)
    message = str(info.value)
    assert "unknown key 'gear_ratoi' (did you mean 'gear_ratio'?)" in message
    assert message.count(str(path)) == 1
    from symsusp.models import get_model
    with pytest.raises(InputError, match=r"sprung_mas is not a parameter of the .* \(did "
                       r"you mean 'sprung_mass'\?\)"):
        get_model("rig").parameters(DEFAULT_RIG, electrical_damping=100.0, sprung_mas=30.0)
