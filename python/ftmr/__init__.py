"""ftmr: fault-tolerant multirotor design and verification, from Python.

The functions here call the C++ library (not the command-line tools) and return results that
hold exactly the figures the matching CLI prints with ``--json`` (``result.to_json()`` is that
text, produced by the same formatter), with numeric lists as numpy arrays.

Conventions (as at the command line, docs/cli.md):
  * rotors are numbered from 1 (rotor 1 = the first ``[[rotors]]`` of the airframe file);
  * SI units; body frame B is x forward, y left, z up (FLU); world frame z up;
  * angles are in radians unless the argument or field name ends in ``_deg``;
  * bad input raises ``ValueError`` with the library's message (naming the file, key or
    argument and the violated condition); run-time failures raise ``RuntimeError``;
  * long studies release the GIL; Ctrl-C (SIGINT) stops them with ``KeyboardInterrupt``;
    ``progress`` callbacks are called on the calling thread.

Start with ``help(ftmr.hover_after_failure)``; docs/python.md has a session and the examples/.
"""

import json as _json
import numbers as _numbers
import os as _os

import numpy as _np

from . import _ftmr

__all__ = [
    "Airframe", "Result", "Record", "hover_after_failure", "design_tilt", "optimise_phi_pe",
    "run_scenario", "verify_envelope", "import_px4", "import_sdf", "preset", "DATA_DIR",
]

#: The shipped data folder (data/: airframes/, vehicles/, scenarios/, reference/).
DATA_DIR = _ftmr.data_dir


def preset(name):
    """Path of a shipped airframe preset, e.g. ``preset("hexacopter_paper")`` ->
    ``<DATA_DIR>/airframes/hexacopter_paper.toml``."""
    return _os.path.join(DATA_DIR, "airframes", name + ".toml")


# ---------------------------------------------------------------------------------------------
# Results


def _is_number(x):
    return isinstance(x, _numbers.Real) and not isinstance(x, bool)


def _wrap(value):
    """JSON value -> Python: objects become Record, lists of numbers numpy float arrays (lists
    of equal-length number lists 2-D arrays); lists with null, strings or objects stay lists."""
    if isinstance(value, dict):
        return Record(value)
    if isinstance(value, list):
        if value and all(_is_number(v) for v in value):
            return _np.asarray(value, dtype=float)
        if (value and all(isinstance(v, list) and v and all(_is_number(x) for x in v) for v in value)
                and len({len(v) for v in value}) == 1):
            return _np.asarray(value, dtype=float)
        return [_wrap(v) for v in value]
    return value


class Record:
    """A JSON object of a result: ``r.key`` or ``r["key"]`` (numeric lists as numpy arrays,
    nested objects as Record, null as None); ``r.to_dict()`` is the plain JSON data."""

    __slots__ = ("_data",)

    def __init__(self, data):
        object.__setattr__(self, "_data", data)

    def __getitem__(self, key):
        return _wrap(self._data[key])

    def __getattr__(self, key):
        try:
            return _wrap(self._data[key])
        except KeyError:
            raise AttributeError(f"no field {key!r} (fields: {', '.join(self._data)})") from None

    def __contains__(self, key):
        return key in self._data

    def __iter__(self):
        return iter(self._data)

    def keys(self):
        return self._data.keys()

    def to_dict(self):
        return _json.loads(_json.dumps(self._data))

    def __dir__(self):
        return list(self._data)

    def __repr__(self):
        return f"Record({', '.join(self._data)})"


class Result(Record):
    """A study's result: the JSON object the CLI prints with ``--json``, as a Record.
    ``to_json()`` returns that text exactly (same formatter; the CLI's bytes for the same inputs,
    but for wall-clock "time_ms" figures where a study reports them)."""

    __slots__ = ("_json_text",)

    def __init__(self, json_text):
        Record.__init__(self, _json.loads(json_text))
        object.__setattr__(self, "_json_text", json_text)

    def to_json(self):
        """The JSON text of the library's formatter, as the matching CLI prints it with --json."""
        return self._json_text

    def __repr__(self):
        return f"Result({', '.join(self._data)})"


class HoverResult(Result):
    """Result of hover_after_failure: ``cases`` (one Record per failure set, fields as in the
    CLI's JSON: failed (1-based), verdict, verdict_reason, controllable, still_hover,
    spinning_hover, robustness ...), plus ``verdicts`` {(1-based rotors): verdict}."""

    @property
    def verdicts(self):
        return {tuple(c["failed"]): c["verdict"] for c in self._data["cases"]}


class EnvelopeResult(Result):
    """Result of verify_envelope: the CLI's JSON (settings, summary per controller, ``cells``)
    and ``grid(field, controller)``: a numpy array [n_phi0, n_theta0] of one cell field."""

    @property
    def phi0_deg(self):
        """Initial roll of the grid rows, deg."""
        return _np.unique([c["phi0_deg"] for c in self._data["cells"]])

    @property
    def theta0_deg(self):
        """Initial pitch of the grid columns, deg."""
        return _np.unique([c["theta0_deg"] for c in self._data["cells"]])

    def grid(self, field, controller):
        """Cell field `field` (e.g. "simulated_recovered", "certified", "max_attitude_error_deg") of
        `controller` ("PD", "SMC", "BSC") as a float array [i_phi0, j_theta0]; booleans as 0/1,
        null as nan (absent figures: see the cell's null_reasons)."""
        phi, theta = self.phi0_deg, self.theta0_deg
        g = _np.full((phi.size, theta.size), _np.nan)
        found = False
        for c in self._data["cells"]:
            if c.get("controller") != controller:
                continue
            if field not in c:
                raise ValueError(f"field: expected a numeric or boolean cell field ({', '.join(sorted(c))}), "
                                 f"got {field!r}")
            v = c[field]
            if isinstance(v, str):
                raise ValueError(f"field: {field!r} is a string field, not a number")
            found = True
            i = int(_np.searchsorted(phi, c["phi0_deg"]))
            j = int(_np.searchsorted(theta, c["theta0_deg"]))
            g[i, j] = _np.nan if v is None else float(v)
        if not found:
            raise ValueError(f"controller: expected one of the sweep's controllers, got {controller!r}")
        return g


# ---------------------------------------------------------------------------------------------
# Airframes


def _toml_value(v, key):
    if isinstance(v, bool):
        return "true" if v else "false"
    if _is_number(v):
        if isinstance(v, _numbers.Integral):
            return str(int(v))
        return repr(float(v))  # shortest text that reads back to the same double
    if isinstance(v, str):
        return _json.dumps(v)  # a TOML basic string (JSON escapes are TOML escapes)
    if isinstance(v, (list, tuple, _np.ndarray)):
        return "[" + ", ".join(_toml_value(x, key) for x in v) + "]"
    raise ValueError(f"{key}: expected a number, string, bool or list, got {type(v).__name__}")


def _toml_from_dict(d):
    """TOML text of an airframe dict (the structure of the airframe file, docs/airframe-format.md)."""
    lines, tables = [], []
    for k, v in d.items():
        if isinstance(v, dict):
            tables.append((k, v, False))
        elif isinstance(v, (list, tuple)) and v and all(isinstance(x, dict) for x in v):
            tables.append((k, v, True))
        else:
            lines.append(f"{k} = {_toml_value(v, k)}")
    for k, v, array in tables:
        for i, t in enumerate(v if array else [v]):
            lines.append("")
            lines.append(f"[[{k}]]" if array else f"[{k}]")
            for kk, vv in t.items():
                where = f"{k}[{i}].{kk}" if array else f"{k}.{kk}"
                if isinstance(vv, dict):
                    raise ValueError(f"{where}: expected a value, got a table")
                lines.append(f"{kk} = {_toml_value(vv, where)}")
    return "\n".join(lines) + "\n"


class Airframe:
    """A multirotor as the library models it (docs/airframe-format.md): body (mass kg, inertia
    kg m^2, gravity m/s^2, drags) and rotors (position m and unit axis in B = FLU, spin,
    thrust_coefficient N per command unit, moment_ratio m, command limits). Validated on every
    construction: a bad description raises ValueError naming the file (or "<dict>"), the key and
    the violated condition. Rotor keys in loader messages are 0-based (rotors[0] = rotor 1).

    Build with Airframe.load(path), Airframe.from_dict(d), Airframe.from_toml(text), or the
    importers ftmr.import_px4 / ftmr.import_sdf.
    """

    __slots__ = ("_a",)

    def __init__(self, native):
        self._a = native

    @classmethod
    def load(cls, path):
        """Read and validate an airframe TOML file (e.g. ftmr.preset("x500_gz"))."""
        return cls(_ftmr.Airframe.load(_os.fspath(path)))

    @classmethod
    def from_toml(cls, text, source_name="<string>"):
        """Parse airframe TOML text; `source_name` names it in error messages."""
        return cls(_ftmr.Airframe.parse(text, source_name))

    @classmethod
    def from_dict(cls, d):
        """An airframe from a dict with the structure of the TOML file (as to_dict() returns):
        name, source, notes, body {...}, rotor_default {...} (optional), rotors [{...}, ...]."""
        if not isinstance(d, dict):
            raise ValueError(f"airframe: expected a dict, got {type(d).__name__}")
        return cls(_ftmr.Airframe.parse(_toml_from_dict(d), "<dict>"))

    def to_toml(self):
        """The airframe file text (every key written; numbers read back to the same double)."""
        return self._a.to_toml()

    def to_dict(self):
        """The airframe as a dict with the structure of its TOML file (every rotor key written)."""
        import tomllib
        return tomllib.loads(self._a.to_toml())

    def save(self, path):
        """Write the TOML file atomically (a temporary renamed into place: never a partial file)."""
        self._a.save(_os.fspath(path))

    def effectiveness(self, failed=None, remove=False):
        """Effectiveness (allocation) matrix, numpy [6, n]: column i is the body wrench of rotor
        i per command unit, rows [tau_x, tau_y, tau_z, f_x, f_y, f_z] (N m, N) in B:
        f = k a, tau = k (p x a) + s c k a (s = +1 for cw seen from above). `failed`: 1-based
        rotors whose columns are zeroed (or removed with remove=True: n - |failed| columns, the
        healthy rotors in order)."""
        return self._a.effectiveness(None if failed is None else [int(k) for k in failed], bool(remove))

    @property
    def name(self):
        return self._a.name

    @property
    def file(self):
        """The file it was loaded from ("" otherwise); echoed in study results."""
        return self._a.file

    @property
    def num_rotors(self):
        return self._a.num_rotors

    @property
    def mass(self):
        """kg"""
        return self._a.mass

    @property
    def weight(self):
        """m g, N"""
        return self._a.weight

    def __repr__(self):
        return f"Airframe({self.name!r}, {self.num_rotors} rotors, {self.mass} kg)"


def _native(airframe):
    if isinstance(airframe, Airframe):
        return airframe._a
    if isinstance(airframe, (str, _os.PathLike)):
        return Airframe.load(airframe)._a
    raise ValueError(f"airframe: expected an ftmr.Airframe or a file path, got {type(airframe).__name__}")


def _rotors(failed, what="failed"):
    if failed is None:
        return None
    if isinstance(failed, _numbers.Integral):
        return [int(failed)]
    return [int(k) for k in failed]


# ---------------------------------------------------------------------------------------------
# Importers


def import_px4(path, overlay=None, *, mass=None, inertia=None, max_thrust_per_rotor=None, gravity=None,
               rotor_drag_coefficient=None, rolling_moment_coefficient=None, motor_constant=None, name=None):
    """Airframe of PX4 control-allocation parameters (QGC .params, Mission Planner NAME,VALUE, or
    an airframe script's ``param set-default`` lines), as ``import-airframe --px4`` builds it
    (docs/importers.md): PX4's body FRD converted to FLU (position (PX, -PY, -PZ), axis
    (AX, -AY, -AZ)), spin ccw where KM > 0, moment_ratio |KM|, command_max = max_thrust_per_rotor
    * CT / max CT (commands in N). PX4 parameters carry no mass, inertia or thrust: give them in
    the `overlay` TOML file and/or as keywords (keywords override the file): mass kg, inertia
    [Ixx, Iyy, Izz] or 9 row-major values kg m^2, max_thrust_per_rotor N, gravity m/s^2,
    rotor drag of every rotor (rotor_drag_coefficient N s/m per rad/s, rolling_moment_coefficient
    N s per rad/s, motor_constant N s^2/rad^2). Rotor k of the result = CA_ROTOR{k-1}.
    `name` defaults to the file's stem. ValueError for a bad file or value."""
    return Airframe(_ftmr.import_px4(_os.fspath(path), "" if overlay is None else _os.fspath(overlay), mass,
                                     None if inertia is None else [float(x) for x in inertia],
                                     max_thrust_per_rotor, gravity, rotor_drag_coefficient,
                                     rolling_moment_coefficient, motor_constant, name or ""))


def import_sdf(path, model_path=(), *, name=None):
    """Airframe of a Gazebo SDF (or expanded URDF) model with MulticopterMotorModel plugins, as
    ``import-airframe --sdf`` builds it: mass and inertia of base_link, rotor k = motorNumber
    k-1, position and axis (+z) of the plugin's link in base_link's frame (FLU), command_max =
    motorConstant * maxRotVelocity^2 N, the plugin's rotor drag. `model_path`: folders holding
    model://NAME directories for <include>. `name` defaults to the model's name."""
    if isinstance(model_path, (str, _os.PathLike)):
        model_path = [model_path]
    return Airframe(_ftmr.import_sdf(_os.fspath(path), [_os.fspath(p) for p in model_path], name or ""))


# ---------------------------------------------------------------------------------------------
# Studies


def hover_after_failure(airframe, failed=None, *, max_failures=1, max_rate=50.0, max_orbit_radius=1.0,
                        position_error_mm=5.0, axis_error_deg=1.0, yaw_damping_points=9, yaw_damping_range=4.0,
                        progress=None):
    """After losing rotors, can the vehicle still hover - with full attitude control
    ("controllable"), still (constant attitude, zero torque, "still"), only spinning about a
    world-vertical axis ("spinning") or not at all ("none")? (library: equilibrium::
    hover_after_failure; CLI: hover-after-failure; docs/hover-verdicts.md.)

    airframe      ftmr.Airframe (or a file path).
    failed        one failure set of 1-based rotors, e.g. [2, 5] (or 3); None: every set of
                  1..max_failures rotors (max_failures=2 adds every pair).
    max_rate      rad/s, cap on the spin rate |Omega| of a spinning hover (> 0).
    max_orbit_radius  m, cap on its orbit radius (> 0).
    position_error_mm, axis_error_deg   the geometry-error box of the robustness check of
                  controllable / still verdicts (mm per position coordinate, deg per axis plane).
    yaw_damping_points, yaw_damping_range   the yaw-damping study of airframes without yaw
                  damping (0 points: off; range in units of k_ref).
    progress      None or f(done, total), called between failure sets.

    Returns a HoverResult with the CLI's --json fields: ``cases[i]`` has failed (1-based),
    verdict, verdict_reason, still_hover (margin_N, tilt_deg, thrusts_N [n] numpy, ...),
    spinning_hover (margin_N, body_rate_rad_s [3] in B, yaw_rate_rad_s, tilt_deg, thrusts_N,
    orbit_radius_m, decided_by, ...). Margins are N of rotor thrust, min_i min(F_i - F_lo,
    F_hi - F_i); a missing figure is None with a "<key>_reason". ``to_json()`` equals the CLI's
    ``hover-after-failure --airframe FILE [--failed 2,5] --json`` for the same inputs, except the
    solvers' wall-clock "time_ms" figures (measured per run)."""
    return HoverResult(_ftmr.hover_after_failure(_native(airframe), _rotors(failed), int(max_failures),
                                                 float(max_rate), float(max_orbit_radius),
                                                 float(position_error_mm), float(axis_error_deg),
                                                 int(yaw_damping_points), float(yaw_damping_range), progress))


def design_tilt(airframe, qmax=0.01, *, failed=None, theta_min_deg=60.0, theta_max_deg=120.0, step_deg=0.5,
                torque_plus_thrust=False, progress=None):
    """Uniform rotor tilt for single-rotor-failure tolerance (Giribet et al.; library:
    analysis::design_tilt; CLI: design-tilt-angle). theta = 90 deg is the vertical rotor (axis
    a_i = -cos(theta) d_i + sin(theta) z_B); the sweep runs theta_min_deg..theta_max_deg by
    step_deg. qmax: torque bound to allocate after a failure, N m. failed: one 1-based rotor, or
    None for every single failure. torque_plus_thrust: f(theta) with the vertical thrust fixed
    to m g as well. progress: None or f(line).

    Returns a Result with the CLI's --json fields (the sweep's curves as numpy arrays, the
    recommended angles in deg, per-rotor figures with 1-based rotors); ``to_json()`` equals
    ``design-tilt-angle --airframe FILE --qmax Q --json``."""
    return Result(_ftmr.design_tilt(_native(airframe), float(qmax), None if failed is None else int(failed),
                                    float(theta_min_deg), float(theta_max_deg), float(step_deg),
                                    bool(torque_plus_thrust), progress))


def optimise_phi_pe(airframe, failed_rotor=4, *, phi0_deg=20.0, phi_pe="optimal", solver="both", margin="10%",
                    distance=10.0, travel_time=None, progress=None):
    """Safest periodic equilibrium of a quadrotor that lost one rotor (Nam et al. Remarks 4, 5;
    library: study_failed_quadrotor; CLI: optimise-phiPE): the PE roll phi_PE maximising the
    rotor saturation margin (N) over its exact allowable range (Ipopt and/or NLopt,
    cross-checked), the certified ASMP horizon (eq. (29)) from phi0_deg, and the PSMP amplitude.

    failed_rotor  1-based lost rotor (the paper's R4 = 4).
    phi0_deg      initial roll, deg (|.| < 90).
    phi_pe        the phi_PE compared with: "optimal", "paper" (40 deg) or degrees (number).
    solver        "nlopt", "ipopt" or "both".
    margin        PSMP thrust margin: "10%" of F_max, or newtons ("0.5N" / "0.5").
    distance      m, travel distance of the PSMP (F.7); travel_time s (optional).
    progress      None or f(line).

    Returns a Result with the CLI's --json fields (angles in deg); ``to_json()`` equals
    ``optimise-phiPE --airframe FILE --failed-rotor K --json`` except the solvers' wall-clock
    "time_ms" figures."""
    phi = phi_pe if isinstance(phi_pe, str) else repr(float(phi_pe))
    return Result(_ftmr.optimise_phi_pe(_native(airframe), int(failed_rotor), float(phi0_deg), phi, str(solver),
                                        str(margin), float(distance),
                                        None if travel_time is None else float(travel_time), progress))


def _flags(kwargs):
    """Keyword arguments -> command-line flags: key_name=v -> --key-name v; True -> the flag
    alone, False/None -> left out; a list or tuple -> its values in turn."""
    out = []
    for k, v in kwargs.items():
        flag = "--" + k.replace("_", "-")
        if v is None or v is False:
            continue
        if v is True:
            out.append(flag)
        elif isinstance(v, (list, tuple, _np.ndarray)):
            out.append(flag)
            out.extend(repr(float(x)) if _is_number(x) and not isinstance(x, _numbers.Integral) else str(x)
                       for x in v)
        else:
            out += [flag, repr(float(v)) if _is_number(v) and not isinstance(v, _numbers.Integral) else str(v)]
    return out


def run_scenario(scenario, *, threads=1, progress=None, **options):
    """Fly a scenario of Nam et al. Section 5 or one of your own (library: run_scenario; CLI:
    simulate-scenario; docs/scenarios.md). `scenario`: a shipped name ("I", "I-2", "II",
    "II-rest", "III") or the path of a scenario TOML file. Every other keyword is a
    simulate-scenario flag with "_" for "-" and the CLI's units (degrees, 1-based rotors), e.g.
    controller="BSC", airframe="my.toml", grid_step=10, grid_range=40, runs=20; True
    for a flag without value. threads: worker threads (results do not depend on it).
    progress: None or f(line).

    Returns a Result with the CLI's --json fields; ``to_json()`` equals
    ``simulate-scenario --scenario NAME ... --json``."""
    first = ["--scenario-file", _os.fspath(scenario)] if (isinstance(scenario, _os.PathLike) or
                                                          str(scenario).endswith(".toml")) else ["--scenario",
                                                                                                 str(scenario)]
    for bad in ("json", "out", "timings", "shard", "threads"):
        if bad in options:
            raise ValueError(f"{bad}: not an option of ftmr.run_scenario (a CLI output flag)")
    return Result(_ftmr.run_scenario(first + _flags(options), int(threads), progress))


def verify_envelope(airframe, failed_rotor=4, *, phi0_range_deg=(-40.0, 40.0), theta0_range_deg=(-40.0, 40.0),
                    step_deg=10.0, controller="all", threads=1, progress=None, **options):
    """Recovery envelope of a quadrotor after the loss of one rotor (library: run_envelope; CLI:
    verify-envelope; docs/envelope.md): per cell (phi0, theta0) of the grid and controller (PD,
    SMC, BSC) whether the planner certifies it (eq. (29)) and whether the closed loop recovers.

    failed_rotor      1-based lost rotor.
    phi0_range_deg, theta0_range_deg   (lo, hi) initial roll / pitch, deg; step_deg grid step.
    controller        "PD", "SMC", "BSC" or "all".
    options           any other verify-envelope flag, "_" for "-", CLI units: setup="paper",
                      phi_pe=[40], dt=0.01, duration=15, uncertainty_mass=0.1, draws=5, ...
    threads           worker threads (results do not depend on it); progress: None or
                      f(cases_done, cases_total).

    Returns an EnvelopeResult: the CLI's --json fields, and ``grid(field, controller)`` numpy
    arrays [phi0, theta0] of any cell field; ``to_json()`` equals ``verify-envelope --airframe
    FILE --failed-rotor K --phi0-range LO HI --theta0-range LO HI --step S --json``."""
    for bad in ("json", "out", "timings", "airframe", "threads"):
        if bad in options:
            raise ValueError(f"{bad}: not an option of ftmr.verify_envelope")
    flags = _flags(dict(failed_rotor=int(failed_rotor), phi0_range=tuple(phi0_range_deg),
                        theta0_range=tuple(theta0_range_deg), step=step_deg, controller=controller, **options))
    return EnvelopeResult(_ftmr.verify_envelope(_native(airframe), flags, int(threads), progress))
