"""import_px4 / import_sdf against import-airframe (the same library calls): every value of the
airframe equal; only name, source and notes are worded by each edge."""
import os
import tomllib

import pytest

import ftmr
from conftest import DATA, run_cli

X500 = os.path.join(DATA, "vehicles", "x500")
LABEL = ("name", "source", "notes")


def body_and_rotors(d):
    return {k: v for k, v in d.items() if k not in LABEL}


def cli_import(tmp_path, *args):
    out = tmp_path / "cli.toml"
    run_cli("import-airframe", *args, "--out", str(out))
    with open(out, "rb") as f:
        return tomllib.load(f)


def test_import_px4_equals_the_cli(tmp_path):
    script, overlay = os.path.join(X500, "4001_gz_x500"), os.path.join(X500, "px4_overlay.toml")
    a = ftmr.import_px4(script, overlay)
    assert body_and_rotors(a.to_dict()) == body_and_rotors(cli_import(tmp_path, "--px4", script, "--overlay", overlay))
    assert a.name == "4001_gz_x500" and a.num_rotors == 4


def test_import_px4_keywords_override_the_overlay(tmp_path):
    params, overlay = os.path.join(X500, "x500.params"), os.path.join(X500, "px4_overlay.toml")
    a = ftmr.import_px4(params, overlay, mass=2.5, max_thrust_per_rotor=9.0, motor_constant=1e-5)
    cli = cli_import(tmp_path, "--px4", params, "--overlay", overlay, "--mass", "2.5", "--max-thrust-per-rotor", "9",
                     "--motor-constant", "1e-5")
    assert body_and_rotors(a.to_dict()) == body_and_rotors(cli)
    assert a.mass == 2.5


def test_import_sdf_equals_the_cli_and_the_preset(tmp_path):
    sdf, models = os.path.join(X500, "models", "x500", "model.sdf"), os.path.join(X500, "models")
    a = ftmr.import_sdf(sdf, model_path=[models])
    cli = cli_import(tmp_path, "--sdf", sdf, "--model-path", models)
    assert body_and_rotors(a.to_dict()) == body_and_rotors(cli)
    # data/airframes/x500_gz.toml was written by import-airframe from these files (its source).
    assert body_and_rotors(a.to_dict()) == body_and_rotors(ftmr.Airframe.load(ftmr.preset("x500_gz")).to_dict())


def test_import_errors_name_the_missing_value():
    with pytest.raises(ValueError, match="mass"):
        ftmr.import_px4(os.path.join(X500, "4001_gz_x500"))  # no overlay: PX4 has no mass
    with pytest.raises(ValueError, match="motor_constant: expected a finite number > 0"):
        ftmr.import_px4(os.path.join(X500, "4001_gz_x500"), os.path.join(X500, "px4_overlay.toml"), motor_constant=-1)
    with pytest.raises(ValueError, match="no_such.sdf"):
        ftmr.import_sdf("no_such.sdf")
    with pytest.raises(ValueError, match="model_path: .*: not a directory"):
        ftmr.import_sdf(os.path.join(X500, "models", "x500", "model.sdf"), model_path=["/no/such/dir"])
