"""Airframe: load / from_dict / to_dict / to_toml / save / effectiveness and their errors."""
import math
import os
import tomllib

import numpy as np
import pytest

import ftmr
from conftest import preset


def test_load_reads_the_file():
    a = ftmr.Airframe.load(preset("hexacopter_paper"))
    with open(preset("hexacopter_paper"), "rb") as f:
        raw = tomllib.load(f)  # independent parse of the same file (Python's tomllib)
    assert a.name == raw["name"]
    assert a.num_rotors == len(raw["rotors"]) == 6
    assert a.mass == raw["body"]["mass"]
    assert a.weight == raw["body"]["mass"] * raw["body"].get("gravity", 9.81)  # m g, airframe_io.hpp default g
    assert a.file == preset("hexacopter_paper")


@pytest.mark.parametrize("name", ["hexacopter_paper", "quadrotor_paper", "x500_gz", "x500_px4"])
def test_dict_round_trip_is_exact(name):
    a = ftmr.Airframe.load(preset(name))
    d = a.to_dict()
    b = ftmr.Airframe.from_dict(d)
    # format_airframe writes numbers that read back to the same double (airframe_io.hpp), so
    # the text of the rebuilt airframe is the text of the original.
    assert b.to_toml() == a.to_toml()
    assert b.to_dict() == d


def test_effectiveness_matches_the_formula():
    a = ftmr.Airframe.load(preset("x500_gz"))
    d = a.to_dict()
    W = a.effectiveness()
    assert W.shape == (6, 4)
    # Column i, computed here from the dict (core/effectiveness.hpp, docs/conventions.md):
    # f = k a, tau = k (p x a) + s c k a, s = +1 for cw seen from above.
    for i, r in enumerate(d["rotors"]):
        ax = np.asarray(r["axis"], float)
        ax /= np.linalg.norm(ax)
        k, c = r["thrust_coefficient"], r["moment_ratio"]
        s = 1.0 if r["spin"] == "cw" else -1.0
        f = k * ax
        tau = k * np.cross(np.asarray(r["position"], float), ax) + s * c * k * ax
        np.testing.assert_allclose(W[:, i], np.concatenate([tau, f]), rtol=0, atol=1e-15)


def test_effectiveness_failed_rotors_are_one_based():
    a = ftmr.Airframe.load(preset("hexacopter_paper"))
    W = a.effectiveness()
    Z = a.effectiveness(failed=[2, 5])
    assert np.all(Z[:, [1, 4]] == 0)  # rotors 2 and 5 = columns 1 and 4
    np.testing.assert_array_equal(Z[:, [0, 2, 3, 5]], W[:, [0, 2, 3, 5]])
    R = a.effectiveness(failed=[2, 5], remove=True)
    np.testing.assert_array_equal(R, W[:, [0, 2, 3, 5]])


def test_save_writes_a_loadable_file(tmp_path):
    a = ftmr.Airframe.load(preset("quadrotor_paper"))
    p = tmp_path / "q.toml"
    a.save(p)
    assert ftmr.Airframe.load(p).to_toml() == a.to_toml()


def test_bad_values_raise_value_error_with_the_loader_message():
    d = ftmr.Airframe.load(preset("quadrotor_paper")).to_dict()
    d["body"]["mass"] = -1.0
    with pytest.raises(ValueError, match=r"<dict>:\d+: body.mass: must be > 0 kg, got -1"):
        ftmr.Airframe.from_dict(d)
    d = ftmr.Airframe.load(preset("quadrotor_paper")).to_dict()
    d["rotors"][1]["spin"] = "left"
    with pytest.raises(ValueError, match=r'rotors\[1\]\.spin: expected "cw" or "ccw", got "left"'):
        ftmr.Airframe.from_dict(d)
    d["rotors"][1]["spin"] = math.nan  # never a NaN into the library
    with pytest.raises(ValueError, match="rotors"):
        ftmr.Airframe.from_dict(d)


def test_missing_file_and_syntax_error():
    with pytest.raises(ValueError, match="no_such.toml"):
        ftmr.Airframe.load("no_such.toml")
    with pytest.raises(ValueError, match=r"mine.toml:1:\d+: TOML syntax error"):
        ftmr.Airframe.from_toml("name = ", "mine.toml")


def test_save_into_a_missing_directory_is_a_runtime_error(tmp_path):
    a = ftmr.Airframe.load(preset("quadrotor_paper"))
    with pytest.raises(RuntimeError):
        a.save(tmp_path / "no" / "such" / "dir" / "a.toml")
    assert not os.path.exists(tmp_path / "no")
