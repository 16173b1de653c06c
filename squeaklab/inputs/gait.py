"""Gait inputs: the load on the head and the femur's rotation over one periodic cycle.

Frames (docs/model.md, "Frames"): pelvis/cup frame, x lateral->medial, y posterior->anterior,
z inferior->superior (right-handed; a left hip, or a right hip mirrored).

Angles are clinical: flexion, abduction and internal rotation positive. The femur's
orientation is the Cardan sequence of the ISB hip joint coordinate system (Wu et al.
2002): flexion about the pelvis x axis, then ab/adduction about the floating y' axis, then
axial rotation about the femur's z'' axis::

    R = Rx(flexion) @ Ry(abduction) @ Rz(-internal_rotation)

(internal rotation turns the femur's anterior face medially, a negative turn about +z in
this frame). ``rotation_model = "cardan"`` gives Omega = vee(R' R^T) exactly;
``"rates"`` is the shortcut of Askari et al. 2014, Omega = (flexion', abduction', -rotation') with the
same signs, so the two can be compared.

The load is the force the femur applies to the head, which pushes the head into the cup.
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..base.errors import GaitFileError
from .spline import PeriodicSpline, smooth_periodic_curve

GAIT_COLUMNS = ("time_s", "load_x_N", "load_y_N", "load_z_N",
                "flexion_deg", "abduction_deg", "rotation_deg")
MIN_GAIT_ROWS = 10
MAX_GAIT_FILE_BYTES = 16 * 2**20
# a hip sees up to ~8 body weights (stumbling, Bergmann et al. 2004): 20 kN per component
# bounds every physiological or simulator load; angles are kept within a turn
MAX_LOAD_N = 20_000.0
MAX_ANGLE_DEG = 180.0
FORCING_INTERVALS_PER_CYCLE = 2000   # 0.5 ms knots at 1 s: well below the load's time scales


def _iso14242_1(phase: np.ndarray, body_weight_N: float, swing_load_N: float = 300.0):
    """Approximation of the ISO 14242-1 walking cycle (the standard's tables are not public).

    Load: 300 N swing, 3 kN peaks at 12.5 % and 50 %, a mid-stance trough we put at 1.5 kN
    at 31 %, back to 300 N at 62 %. Angles: flexion 3.5 + 21.5 cos(2 pi t) (+25/-18 deg),
    abduction +7/-4 deg (adducted in stance), rotation +2/-10 deg. On a simulator the load
    is fixed to the cup, which sits at 30 deg there for 45 deg in vivo: in our pelvis
    frame it points up and 15 deg medially, fixed.
    """
    magnitude = smooth_periodic_curve([(0.0, swing_load_N), (0.125, 3000.0), (0.31, 1500.0),
                                       (0.50, 3000.0), (0.62, swing_load_N), (0.80, swing_load_N)], phase)
    tilt = math.radians(15.0)
    direction = np.array([math.sin(tilt), 0.0, math.cos(tilt)])
    angles = np.column_stack([
        3.5 + 21.5 * np.cos(2 * np.pi * phase),
        1.5 - 5.5 * np.sin(2 * np.pi * phase),
        -4.0 + 6.0 * np.cos(2 * np.pi * (phase - 0.1)),
    ])
    return magnitude[:, None] * direction, angles, "cup"


def _iso14242_4(phase: np.ndarray, body_weight_N: float, swing_load_N: float = 70.0):
    """ISO 14242-4 edge loading after the Leeds method: the ISO 14242-1 cycle with its swing-phase
    load lowered to ``swing_load_N``; the rig's medial-lateral spring (``gait.mismatch_m``,
    ``spring_stiffness_N_m``, ``spring_preload_N``; core ``model.rig_force``) then moves the head
    laterally onto the rim in swing, and the stance load relocates it at heel strike."""
    return _iso14242_1(phase, body_weight_N, swing_load_N)


# Mean peak contact force of level walking in femur axes, %BW, OrthoLoad "Hip III"
# (Bergmann et al. 2016, PLoS ONE 11:e0155612): (67.7, -23.6, -235.8) on the head, with
# OrthoLoad's +x lateral, +y anterior, +z superior. The load that pushes the head into the
# cup is its opposite; in our axes (+x medial) that is (67.7, 23.6, 235.8) %BW: up the
# femur, 16.0 deg medially and 5.5 deg anteriorly.
WALKING_DIRECTION_FEMUR = np.array([67.7, 23.6, 235.8]) / np.linalg.norm([67.7, 23.6, 235.8])


def _walking(phase: np.ndarray, body_weight_N: float, swing_load_N: float = 0.0):
    """Physiological level walking: resultant peak 238 %BW (Bergmann et al. 2001, J Biomech
    34:859, average of 4 patients) at 16 % of the cycle, a second peak of 220 %BW at 50 %,
    swing about 25 %BW; direction fixed in the femur frame (above). The angle curves are
    smooth approximations of typical level-walking hip kinematics (flexion +30/-10 deg,
    ab/adduction +3/-5 deg, rotation +3/-7 deg)."""
    magnitude = body_weight_N * smooth_periodic_curve(
        [(0.16, 2.38), (0.31, 1.65), (0.50, 2.20), (0.62, 0.30), (0.75, 0.22),
         (0.92, 0.30)], phase)
    angles = np.column_stack([
        10.0 + 20.0 * np.cos(2 * np.pi * phase),
        -1.0 - 4.0 * np.sin(2 * np.pi * phase),
        -2.0 + 5.0 * np.cos(2 * np.pi * (phase - 0.1)),
    ])
    return magnitude[:, None] * WALKING_DIRECTION_FEMUR, angles, "femur"


PRESETS = {"iso14242-1": _iso14242_1, "iso14242-4": _iso14242_4, "walking": _walking}


def _rot_x(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def _rot_y(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, z, s], -1), np.stack([z, o, z], -1), np.stack([-s, z, c], -1)], -2)


def _rot_z(a):
    c, s = np.cos(a), np.sin(a)
    z, o = np.zeros_like(a), np.ones_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def femur_rotation(angles_deg: np.ndarray) -> np.ndarray:
    """R (..., 3, 3) taking femur-frame vectors to the pelvis frame (ISB x-y'-z'')."""
    a = np.radians(np.asarray(angles_deg, dtype=float))
    return _rot_x(a[..., 0]) @ _rot_y(a[..., 1]) @ _rot_z(-a[..., 2])


def angular_velocity(angles_deg: np.ndarray, rates_deg_s: np.ndarray, model: str) -> np.ndarray:
    """Head angular velocity (..., 3) in rad/s in the pelvis frame."""
    a = np.radians(np.asarray(angles_deg, dtype=float))
    da = np.radians(np.asarray(rates_deg_s, dtype=float))
    flex_rate, abd_rate, axial_rate = da[..., 0], da[..., 1], -da[..., 2]
    if model == "rates":
        return np.stack([flex_rate, abd_rate, axial_rate], -1)
    # vee(R' R^T) for R = Rx(a) Ry(b) Rz(c): a' e_x + b' Rx e_y + c' Rx Ry e_z
    sa, ca = np.sin(a[..., 0]), np.cos(a[..., 0])
    sb, cb = np.sin(a[..., 1]), np.cos(a[..., 1])
    return np.stack([flex_rate + axial_rate * sb,
                     abd_rate * ca - axial_rate * sa * cb,
                     abd_rate * sa + axial_rate * ca * cb], -1)


@dataclass
class Gait:
    """One periodic gait cycle: load and angles at knots over [0, period_s].

    Attributes
    ----------
    name : str
    period_s : float
        Duration of one cycle, s.
    time_s : array (K,)
        Knot times from 0 to ``period_s``; the first and last knots hold the same values
        (the cycle is closed).
    load_N : array (K, 3)
        The load that pushes the head into the cup, N, in ``load_frame``: ``"cup"`` (fixed,
        as on a hip simulator) or ``"femur"`` (turns with the femur, as telemetric data).
    angles_deg : array (K, 3)
        Flexion, abduction, internal rotation (ISB x-y'-z''), degrees.
    rotation_model : {"cardan", "rates"}
        How the head's angular velocity follows from the angles.
    angular_velocity_rad_s : 3-vector, optional
        Used directly as the head's angular velocity (a constant, for analytic checks).

    Examples
    --------
    >>> g = Gait.steady(load_cup_N=(0, 0, 2000), angular_velocity_rad_s=(2, 0, 0))
    >>> g.load_cup_N(0.3).tolist(), g.omega_rad_s(0.3).tolist()
    ([0.0, 0.0, 2000.0], [2.0, 0.0, 0.0])
    """
    name: str
    period_s: float
    time_s: np.ndarray
    load_N: np.ndarray
    angles_deg: np.ndarray
    load_frame: str = "cup"
    rotation_model: str = "cardan"
    angular_velocity_rad_s: np.ndarray | None = None
    _load: PeriodicSpline = field(init=False, repr=False)
    _angles: PeriodicSpline = field(init=False, repr=False)

    def __post_init__(self):
        self.time_s = np.asarray(self.time_s, dtype=float)
        self.load_N = np.asarray(self.load_N, dtype=float).reshape(-1, 3)
        self.angles_deg = np.asarray(self.angles_deg, dtype=float).reshape(-1, 3)
        self._load = PeriodicSpline(self.time_s, self.load_N)
        self._angles = PeriodicSpline(self.time_s, self.angles_deg)

    @classmethod
    def steady(cls, load_cup_N=(0.0, 0.0, 2000.0), angular_velocity_rad_s=(0.0, 0.0, 0.0),
               period_s: float = 1.0) -> Gait:
        """A constant load in the cup frame and a constant head angular velocity."""
        t = np.linspace(0.0, period_s, 11)
        load = np.tile(np.asarray(load_cup_N, dtype=float), (t.size, 1))
        return cls("steady", period_s, t, load, np.zeros((t.size, 3)), "cup", "cardan",
                   np.asarray(angular_velocity_rad_s, dtype=float))

    def _phase_time(self, t):
        return np.mod(np.asarray(t, dtype=float), self.period_s)

    def angles(self, t) -> np.ndarray:
        """Flexion, abduction, internal rotation (deg) at times ``t``."""
        return self._angles(self._phase_time(t))

    def omega_rad_s(self, t) -> np.ndarray:
        tau = self._phase_time(t)
        if self.angular_velocity_rad_s is not None:
            return np.broadcast_to(self.angular_velocity_rad_s, tau.shape + (3,)).copy()
        return angular_velocity(self._angles(tau), self._angles(tau, 1), self.rotation_model)

    def load_cup_N(self, t) -> np.ndarray:
        tau = self._phase_time(t)
        load = self._load(tau)
        if self.load_frame == "femur":
            load = np.einsum("...ij,...j->...i", femur_rotation(self._angles(tau)), load)
        return load

    def forcing_table(self, intervals: int = FORCING_INTERVALS_PER_CYCLE) -> tuple[np.ndarray, float]:
        """A periodic cubic spline of [load_cup, omega] on a uniform grid, in the form the
        compiled core evaluates in O(1) (``core.forcing``): coefficients (intervals, 6, 4)
        in the knot-normalized local coordinate, and the knot rate in 1/s."""
        t = np.linspace(0.0, self.period_s, intervals + 1)
        values = np.concatenate([self.load_cup_N(t), self.omega_rad_s(t)], axis=1)
        values[-1] = values[0]
        return self.spline_coefficients(t, values), intervals / self.period_s

    @staticmethod
    def spline_coefficients(t: np.ndarray, values: np.ndarray) -> np.ndarray:
        """(intervals, channels, 4): the periodic cubic through ``values`` (intervals + 1, channels)
        on the uniform knots ``t``, in the knot-normalized local coordinate ``core.forcing`` reads."""
        spline = PeriodicSpline(t, values)
        dt = t[1] - t[0]
        scale = np.array([dt**3, dt**2, dt, 1.0])[:, None, None]
        return np.ascontiguousarray(np.transpose(spline.c * scale, (1, 2, 0)))


def preset_gait(name: str, period_s: float = 1.0, body_weight_N: float = 750.0,
                rotation_model: str = "cardan", knots: int = 1000, swing_load_N: float | None = None) -> Gait:
    """A preset cycle (``swing_load_N``: iso14242-4's swing-phase load; None: the preset's own)."""
    phase = np.linspace(0.0, 1.0, knots + 1)
    extra = {} if swing_load_N is None else {"swing_load_N": swing_load_N}
    load, angles, frame = PRESETS[name](phase, body_weight_N, **extra)
    load[-1], angles[-1] = load[0], angles[0]
    return Gait(name, period_s, phase * period_s, load, angles, frame, rotation_model)


def _csv_rows(path: Path, where: str) -> list[list[str]]:
    """The non-empty rows of a UTF-8 CSV file of at most MAX_GAIT_FILE_BYTES."""
    from ..base.errors import SqueaklabError
    from ..base.files import read_input

    try:
        text = read_input(path, MAX_GAIT_FILE_BYTES, "gait.file", "a gait CSV").decode("utf-8-sig")
    except UnicodeDecodeError:
        raise GaitFileError(f"{where}: is not a UTF-8 text CSV") from None
    except SqueaklabError as exc:
        raise GaitFileError(str(exc)) from None
    return [r for r in csv.reader(text.splitlines()) if r and any(c.strip() for c in r)]


def _columns(rows: list[list[str]], where: str) -> dict[str, np.ndarray]:
    """Each of GAIT_COLUMNS as finite numbers, from a header row naming exactly them."""
    if not rows:
        raise GaitFileError(f"{where}: is empty; expected a header with {', '.join(GAIT_COLUMNS)}")
    header = [c.strip() for c in rows[0]]
    missing = [c for c in GAIT_COLUMNS if c not in header]
    unknown = [c for c in header if c not in GAIT_COLUMNS]
    if unknown:
        raise GaitFileError(f"{where}: unknown column(s) {', '.join(map(repr, unknown))}; "
                            f"allowed: {', '.join(GAIT_COLUMNS)}")
    if missing:
        raise GaitFileError(f"{where}: missing column(s) {', '.join(missing)}")
    if len(set(header)) != len(header):
        raise GaitFileError(f"{where}: a column is named twice in the header")
    body = rows[1:]
    if len(body) < MIN_GAIT_ROWS:
        raise GaitFileError(f"{where}: has {len(body)} data rows; at least {MIN_GAIT_ROWS} needed")
    data = np.empty((len(body), len(header)))
    for i, row in enumerate(body):
        line = i + 2
        if len(row) != len(header):
            raise GaitFileError(f"{where}: line {line} has {len(row)} cells; the header has {len(header)}")
        for j, cell in enumerate(row):
            try:
                value = float(cell)
            except ValueError:
                raise GaitFileError(f"{where}: line {line}, column {header[j]}: "
                                    f"{cell.strip()!r} is not a number") from None
            if not math.isfinite(value):
                raise GaitFileError(f"{where}: line {line}, column {header[j]}: "
                                    f"{cell.strip()!r} is not a finite number")
            data[i, j] = value
    return {name: data[:, header.index(name)] for name in GAIT_COLUMNS}


def _check_cycle(cols: dict[str, np.ndarray], where: str) -> None:
    """Loads and angles within their limits; one closed cycle in strictly increasing time from 0."""
    for column, limit, unit in (("load_x_N", MAX_LOAD_N, "N"), ("load_y_N", MAX_LOAD_N, "N"),
                                ("load_z_N", MAX_LOAD_N, "N"), ("flexion_deg", MAX_ANGLE_DEG, "deg"),
                                ("abduction_deg", MAX_ANGLE_DEG, "deg"),
                                ("rotation_deg", MAX_ANGLE_DEG, "deg")):
        worst = int(np.argmax(np.abs(cols[column])))
        if abs(cols[column][worst]) > limit:
            raise GaitFileError(f"{where}: line {worst + 2}, column {column}: "
                                f"{cols[column][worst]:.6g} {unit} is outside +-{limit:g} {unit}")
    time = cols["time_s"]
    if time[0] != 0.0:
        raise GaitFileError(f"{where}: the first time is {time[0]:.12g} s; a cycle starts at 0")
    steps = np.diff(time)
    if np.any(steps <= 0):
        k = int(np.argmax(steps <= 0))
        raise GaitFileError(f"{where}: time_s must increase strictly; line {k + 3} has "
                            f"{time[k + 1]:.12g} after {time[k]:.12g}")
    for name in GAIT_COLUMNS[1:]:
        first, last = cols[name][0], cols[name][-1]
        if not math.isclose(first, last, rel_tol=1e-6, abs_tol=1e-9):
            raise GaitFileError(
                f"{where}: the last row must close the cycle, but {name} is {last:.12g} there and "
                f"{first:.12g} at t = 0; append a row at the cycle length repeating the first row")


def read_gait_csv(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Parse a gait CSV strictly: (time_s, load_N (n, 3), angles_deg (n, 3)).

    One cycle: a header row naming exactly ``GAIT_COLUMNS`` (any order), then at least
    ``MIN_GAIT_ROWS`` rows with strictly increasing times from 0; the last row closes the
    cycle (its time is the cycle length, its values repeat the first row's).
    """
    path = Path(path)
    where = f"gait.file {str(path)!r}"
    cols = _columns(_csv_rows(path, where), where)
    _check_cycle(cols, where)
    load = np.column_stack([cols["load_x_N"], cols["load_y_N"], cols["load_z_N"]])
    angles = np.column_stack([cols["flexion_deg"], cols["abduction_deg"], cols["rotation_deg"]])
    load[-1], angles[-1] = load[0], angles[0]      # exactly closed, for the periodic spline
    return cols["time_s"], load, angles


def gait_from_config(gait_cfg: dict) -> Gait:
    """The ``[gait]`` section of a resolved config -> Gait."""
    from ..base.errors import ConfigError

    frame = gait_cfg.load_frame
    if gait_cfg.file:
        if frame == "auto":
            raise ConfigError("gait.load_frame", frame,
                              "a gait file needs 'cup' (hip simulator) or 'femur' (in vivo)")
        time, load, angles = read_gait_csv(gait_cfg.file)
        if not math.isclose(time[-1], gait_cfg.period_s, rel_tol=1e-9):
            raise ConfigError("gait.period_s", gait_cfg.period_s,
                              f"the gait file covers {time[-1]:.12g} s; set gait.period_s to that "
                              "(a file is not stretched)")
        return Gait(Path(gait_cfg.file).name, float(time[-1]), time, load, angles,
                    frame, gait_cfg.rotation_model)
    gait = preset_gait(gait_cfg.preset, gait_cfg.period_s, gait_cfg.body_weight_N,
                       gait_cfg.rotation_model,
                       swing_load_N=gait_cfg.swing_load_N if gait_cfg.preset == "iso14242-4" else None)
    if frame != "auto":
        gait.load_frame = frame
    return gait
