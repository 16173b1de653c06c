"""Why and when it squeaks: linear (complex-eigenvalue) stability of steady sliding over the gait.

At each instant the load and the head's angular velocity are frozen; the head centre then
has a steady-sliding equilibrium (``core.steady_sliding_state``: the contact normal tilted
from the net load by the friction angle). The 6x6 Jacobian of the state equation there
(``core.jacobian``, analytic) has three pairs of eigenvalues: the normal (Hertz) contact
mode and two tangential "pendulum" modes. A mode with a positive real part grows: the joint
is unstable at that instant and a small disturbance turns into a squeak at that frequency.

The negative slope of the Stribeck law is negative damping along the sliding direction;
Coulomb friction leaves that mode neutral and damps the one across it. The model of Askari
et al. 2014 has nothing else damping the head's tangential motion, so it is unstable at any
friction with c_f > c_d; the support damping (``support.damping_N_s_m``) gives it an onset.

The linearisation uses delta-dot(-) = ``contact.reference_impact_velocity_m_s`` for the
dissipative contact laws (it only sets the damping of the normal mode), unless
``impact_velocity_m_s`` is given (e.g. the value a run ended with).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..inputs.config import INT, argument, resolve_config
from ..core import layout as L
from ..core.linear import NO_LOAD
from ..base.errors import ParameterError, SqueaklabError
from ..inputs.gait import Gait, gait_from_config
from ..inputs.parameters import derive, dynamic_to_static_ratio, model_vector, stem_vector, supported_mass_kg

DEFAULT_POINTS = 500
# a mode that grows by e within 100 ms or faster is self-excited (see StabilityMap.self_excited)
SELF_EXCITED_GROWTH_1_S = 10.0
# a growth rate below this fraction of the mode's own rate is numerical noise: the
# frictionless pendulum comes out of the eigen-solver with |Re| ~ 1e-12 of |lambda|
GROWTH_NOISE = 1e-6
FRICTION_SEARCH = (1e-3, 1.0)       # dry CoC friction stays below ~0.6
FRICTION_TOLERANCE = 1e-3
DAMPING_SEARCH_N_S_M = (1.0, 1e6)
DAMPING_TOLERANCE = 1e-4            # relative


@dataclass
class StabilityMap:
    """Linear stability of steady sliding at each instant of the gait (arrays of length N).

    ``growth_rate_1_s`` is the largest real part of any eigenvalue: > 0 means a small
    disturbance grows (the instant is unstable). It is usually an oscillatory tangential
    mode; where the Stribeck slope is steep enough (low sliding speed under a high load)
    the mode is over-damped the wrong way and the growth is a real, non-oscillatory
    divergence (``divergent``): the linear face of stick-slip.
    ``frequency_Hz``, ``damping_ratio`` (-Re/|lambda|) and ``oscillatory_growth_rate_1_s``
    describe the most unstable *oscillatory* mode, and ``motion`` where its displacement lies
    relative to the contact normal ('tangential' or 'normal'), or '' where the head is not in
    contact (no net load). The pendulum frequency sqrt(F/(m (c + delta)))/2 pi (F the net load) and the
    equilibrium's normal force, sliding speed and friction coefficient are given beside it.
    Where friction is high enough to carry the contact normal onto the axis of Omega no
    steady sliding exists (the head sticks): ``motion`` says 'no sliding' and the mode
    values are NaN; such instants are not counted as unstable.
    """
    time_s: np.ndarray
    growth_rate_1_s: np.ndarray
    oscillatory_growth_rate_1_s: np.ndarray
    frequency_Hz: np.ndarray
    damping_ratio: np.ndarray
    motion: np.ndarray
    normal_force_N: np.ndarray
    sliding_speed_m_s: np.ndarray
    friction_coefficient: np.ndarray
    pendulum_frequency_Hz: np.ndarray
    settings: dict = field(default_factory=dict)
    slope_free_growth_rate_1_s: np.ndarray | None = None   # the growth with mu'(v) set to 0
    coupled_modes_Hz: np.ndarray | None = None   # (N, 2): at mode coupling, the frictionless pair

    @property
    def self_excited(self) -> np.ndarray:
        """Instants where a disturbance grows by at least e within 1 / SELF_EXCITED_GROWTH_1_S
        (100 ms, less than a gait phase): friction feeds the vibration faster than anything
        takes it out. What the squeak verdict calls self-excited."""
        return np.nan_to_num(self.growth_rate_1_s, nan=-np.inf) >= SELF_EXCITED_GROWTH_1_S

    @property
    def mechanism(self) -> np.ndarray:
        """Per self-excited instant: 'mode coupling' when it stays self-excited with the
        friction slope removed from the Jacobian (the follower friction force couples two
        modes), 'negative slope' when it does not (the falling friction law is negative
        damping); '' elsewhere, or where it was not computed."""
        if self.slope_free_growth_rate_1_s is None:
            return np.full(self.time_s.size, "", dtype=object)
        coupled = np.nan_to_num(self.slope_free_growth_rate_1_s, nan=-np.inf) >= SELF_EXCITED_GROWTH_1_S
        return np.where(self.self_excited, np.where(coupled, "mode coupling", "negative slope"), "")

    @property
    def unstable(self) -> np.ndarray:
        """Instants where some mode grows faster than numerical noise (GROWTH_NOISE of the
        mode's own rate)."""
        scale = np.where(np.isfinite(self.frequency_Hz), 2 * math.pi * np.abs(self.frequency_Hz), 0.0)
        scale = np.maximum(scale, np.abs(np.nan_to_num(self.growth_rate_1_s)))
        return np.nan_to_num(self.growth_rate_1_s, nan=-np.inf) > GROWTH_NOISE * scale

    @property
    def divergent(self) -> np.ndarray:
        """Instants where the leading growth is non-oscillatory (beyond the oscillatory one)."""
        lead = self.growth_rate_1_s
        osc = np.where(np.isfinite(self.oscillatory_growth_rate_1_s), self.oscillatory_growth_rate_1_s, -np.inf)
        with np.errstate(invalid="ignore"):
            ahead = np.isfinite(lead) & (lead > osc + 1e-9 * np.abs(np.nan_to_num(lead)))
        return self.unstable & ahead

    def summary(self) -> dict:
        from ..base.intervals import intervals_where

        unstable = self.unstable
        i = _argmax(self.growth_rate_1_s)
        j = _argmax(self.oscillatory_growth_rate_1_s)
        return {
            "points": int(self.time_s.size),
            "unstable_fraction": float(unstable.mean()) if unstable.size else 0.0,
            "no_sliding_fraction": float(np.mean(self.motion == "no sliding")),
            "unstable_intervals_s": intervals_where(self.time_s, unstable),
            "max_growth_rate_1_s": float(self.growth_rate_1_s[i]),
            "max_growth_time_s": float(self.time_s[i]),
            "max_growth_divergent": bool(self.divergent[i]),
            "max_growth_frequency_Hz": None if self.divergent[i] else float(self.frequency_Hz[i]),
            "max_oscillatory_growth_rate_1_s": float(self.oscillatory_growth_rate_1_s[j]),
            "max_oscillatory_growth_frequency_Hz": float(self.frequency_Hz[j]),
            "max_oscillatory_growth_time_s": float(self.time_s[j]),
            "max_oscillatory_growth_motion": str(self.motion[j]),
            "divergent_fraction": float(self.divergent.mean()) if unstable.size else 0.0,
            "unstable_rule": f"largest eigenvalue real part above {GROWTH_NOISE:g} of "
                             "the mode's own rate",
            "settings": self.settings,
        }


def _argmax(values: np.ndarray) -> int:
    return int(np.nanargmax(values)) if np.any(np.isfinite(values)) else 0


def _checked_points(points) -> int:
    return argument("points", points, INT, 2, 100_000)


def _instants(gait: Gait, times, points) -> np.ndarray:
    if times is None:
        return np.arange(_checked_points(points)) * gait.period_s / points
    t = np.atleast_1d(np.asarray(times, dtype=float))
    if t.ndim != 1 or t.size == 0 or not np.all(np.isfinite(t)) or np.any(t < 0):
        raise ParameterError("times", times, "must be finite times >= 0 s")
    return t


def _modes(jacobians: np.ndarray, normals: np.ndarray):
    """Per Jacobian: the largest real part of any eigenvalue (it decides stability; it can
    be a real, non-oscillatory divergence), and the most unstable oscillatory mode's growth,
    frequency, damping ratio and the normal share of its displacement."""
    values, vectors = np.linalg.eig(jacobians)
    largest = values.real.max(axis=1)
    oscillatory = values.imag > 1e-9 * np.abs(values)
    growth = np.where(oscillatory, values.real, -np.inf)
    pick = np.argmax(growth, axis=1)
    rows = np.arange(values.shape[0])
    lam = values[rows, pick]
    shape = vectors[rows, :3, pick]
    normal_share = (np.abs(np.einsum("ij,ij->i", shape, normals)) ** 2
                    / np.maximum(np.sum(np.abs(shape) ** 2, axis=1), 1e-300))
    found = oscillatory[rows, pick]
    nan = np.nan
    return (largest, np.where(found, lam.real, nan), np.where(found, lam.imag / (2 * math.pi), nan),
            np.where(found, -lam.real / np.maximum(np.abs(lam), 1e-300), nan),
            np.where(found, normal_share, nan))


def stability(config: Mapping | str | None = None, times=None, *, overrides=None,
              gait: Gait | None = None, points: int = DEFAULT_POINTS,
              impact_velocity_m_s: float | None = None, mechanism: bool = True) -> StabilityMap:
    """The linear stability map of steady sliding at ``times`` (default: ``points`` instants
    evenly over one gait cycle); ``mechanism`` also classifies each unstable instant (see
    ``StabilityMap.mechanism``; the friction searches leave it out).

    Examples
    --------
    >>> import squeaklab
    >>> from squeaklab import Gait
    >>> m = squeaklab.stability({"gait": {"gravity_m_s2": 0.0}}, [0.0],
    ...                         gait=Gait.steady((0, 0, 2000.0), (2.0, 0, 0)))
    >>> round(float(m.growth_rate_1_s[0]), -2), round(float(m.frequency_Hz[0]), -1)
    (6700.0, 3440.0)
    """
    from .. import core

    cfg = resolve_config(config, overrides)
    if gait is not None and not isinstance(gait, Gait):
        raise ParameterError("gait", gait, "must be a squeaklab.Gait or None")
    gait = gait if gait is not None else gait_from_config(cfg.gait)
    t = _instants(gait, times, points)
    impact = cfg.contact.reference_impact_velocity_m_s
    if impact_velocity_m_s is not None:
        impact = argument("impact_velocity_m_s", impact_velocity_m_s, low=0.0, high=10.0, unit="m/s",
                          open_low=True)
    table, knots_per_s = gait.forcing_table()
    forcing = np.empty((t.size, L.N_FORCING))
    core.eval_forcing_many(t, table, knots_per_s, forcing)
    load = np.ascontiguousarray(forcing[:, L.FORCING_LOAD:L.FORCING_LOAD + 3])
    omega = np.ascontiguousarray(forcing[:, L.FORCING_OMEGA:L.FORCING_OMEGA + 3])
    settings = {"friction": cfg.friction.as_dict(), "support_damping_N_s_m": cfg.support.damping_N_s_m,
                "impact_velocity_m_s": impact, "head_radius_m": cfg.implant.head_radius_m,
                "radial_clearance_m": cfg.implant.radial_clearance_m, "gait": gait.name,
                "period_s": gait.period_s, "frozen": "load and angular velocity at each instant"}
    return linear_map(cfg, t, load, omega, np.full(t.size, impact), settings, mechanism=mechanism)


def stability_of_run(run, times) -> StabilityMap:
    """The linear stability of steady sliding at ``times`` of a simulated run, under the load,
    the angular velocity and the delta-dot(-) the run had there (so it holds for any gait the
    run was made with, a ``Gait.steady`` included). The squeak verdict asks it, frame by
    frame, whether friction feeds the vibration."""
    t = np.asarray(times, dtype=float)

    def at(values):
        values = np.asarray(values)
        if values.ndim == 1:
            return np.interp(t, run.time_s, values)
        return np.ascontiguousarray(np.column_stack([np.interp(t, run.time_s, v) for v in values.T]))

    settings = {"source": "the run's own load, angular velocity and delta-dot(-) at each instant",
                "friction": run.config.friction.as_dict(),
                "support_damping_N_s_m": run.config.support.damping_N_s_m}
    return linear_map(run.config, t, at(run.load_N), at(run.angular_velocity_rad_s),
                      at(run.impact_velocity_m_s), settings)


def _without_slope(model: np.ndarray, mu: float) -> np.ndarray:
    """The model with its friction law flattened at ``mu`` (Coulomb): the same friction force
    at the equilibrium, no slope."""
    flat = model.copy()
    flat[L.FRICTION_LAW] = L.FRICTION_COULOMB
    flat[L.MU_DYNAMIC] = mu
    return flat


@dataclass
class Linearisation:
    """Steady-sliding equilibria and their Jacobians at N instants (state size 6, or 12 with
    a compliant stem)."""
    equilibria: np.ndarray          # (N, n)
    jacobians: np.ndarray           # (N, n, n)
    in_contact: np.ndarray          # (N,) bool
    sticking: np.ndarray            # (N,) bool: no steady sliding exists
    model: np.ndarray
    stem: np.ndarray | None

    def jacobians_with(self, model: np.ndarray, load, omega, impact) -> np.ndarray:
        """The Jacobians at the same equilibria under another parameter vector (the friction
        law changed: the slope removed, or friction switched off)."""
        from .. import core

        out = np.zeros_like(self.jacobians)
        for i in np.flatnonzero(self.in_contact):
            core.jacobian(self.equilibria[i], load[i], omega[i], float(impact[i]), model, self.stem, out[i])
        return out


def linearise(cfg, load, omega, impact) -> Linearisation:
    """The steady-sliding equilibrium and the analytic Jacobian at each row of frozen ``load``
    (N, 3), ``omega`` (N, 3) and delta-dot(-) ``impact`` (N,)."""
    from .. import core

    model, stem = model_vector(cfg), stem_vector(cfg)
    count = load.shape[0]
    n = L.N_Y_RIGID if stem is None else L.N_Y_COMPLIANT
    equilibria = np.zeros((count, n))
    jacobians = np.zeros((count, n, n))
    in_contact = np.zeros(count, dtype=bool)
    sticking = np.zeros(count, dtype=bool)
    for i in range(count):
        used = core.steady_sliding_state(load[i], omega[i], model, stem, equilibria[i])
        if used < 0:        # no net load (the head floats), or no steady sliding (it sticks)
            sticking[i] = used != NO_LOAD
            equilibria[i] = 0.0
            continue
        core.jacobian(equilibria[i], load[i], omega[i], float(impact[i]), model, stem, jacobians[i])
        in_contact[i] = True
    return Linearisation(equilibria, jacobians, in_contact, sticking, model, stem)


def frictionless(model: np.ndarray) -> np.ndarray:
    """The model with friction switched off (the modes that friction couples)."""
    free = model.copy()
    free[L.FRICTION_LAW] = L.FRICTION_NONE
    return free


def _nearest_pair_Hz(frequencies_Hz: np.ndarray, target_Hz: float) -> tuple[float, float]:
    """The two frequencies nearest to ``target_Hz``, lower first."""
    nearest = np.sort(frequencies_Hz[np.argsort(np.abs(frequencies_Hz - target_Hz))[:2]])
    return float(nearest[0]), float(nearest[1])


def modal_frequencies_Hz(jacobian: np.ndarray) -> np.ndarray:
    """The oscillatory modes' frequencies (Im lambda / 2 pi > 0), ascending."""
    values = np.linalg.eigvals(jacobian)
    return np.sort(values.imag[values.imag > 1e-9 * np.abs(values)] / (2 * math.pi))


def linear_map(cfg, t, load, omega, impact, settings: dict, *, mechanism: bool = True) -> StabilityMap:
    """The map at instants ``t`` under frozen ``load`` (N, 3), ``omega`` (N, 3) and delta-dot(-)
    ``impact`` (N,); with ``mechanism``, also the growth with the friction slope removed and,
    where that still grows (mode coupling), the frictionless pair of modes nearest to it."""
    from .. import core

    d = derive(cfg)
    lin = linearise(cfg, load, omega, impact)
    equilibria, in_contact = lin.equilibria, lin.in_contact
    r = np.linalg.norm(equilibria[:, :3], axis=1)
    normals = np.divide(equilibria[:, :3], r[:, None], out=np.zeros((t.size, 3)), where=r[:, None] > 0)
    growth, oscillatory_growth, frequency, damping, normal_share = _modes(lin.jacobians, normals)
    for values in (growth, oscillatory_growth, frequency, damping):
        values[~in_contact] = np.nan
    sliding = cfg.implant.head_radius_m * np.linalg.norm(np.cross(omega, normals), axis=1)
    delta = np.maximum(r - cfg.implant.radial_clearance_m, 0.0)
    normal_force = d.contact_stiffness_N_m1_5 * delta ** 1.5
    mu = np.array([core.friction_coefficient(float(s), lin.model) for s in sliding])
    slope_free = np.full(t.size, np.nan)
    coupled = np.full((t.size, 2), np.nan)
    if mechanism:
        flat = np.zeros_like(lin.jacobians)
        for i in np.flatnonzero(in_contact):
            core.jacobian(equilibria[i], load[i], omega[i], float(impact[i]), _without_slope(lin.model, mu[i]),
                          lin.stem, flat[i])
        slope_free = np.where(in_contact, np.linalg.eigvals(flat).real.max(axis=1), np.nan)
        coupling = in_contact & (np.nan_to_num(slope_free, nan=-np.inf) >= SELF_EXCITED_GROWTH_1_S) \
            & np.isfinite(frequency)
        if coupling.any():
            free = lin.jacobians_with(frictionless(lin.model), load, omega, impact)
            for i in np.flatnonzero(coupling):
                coupled[i] = _nearest_pair_Hz(modal_frequencies_Hz(free[i]), frequency[i])
    weight = np.array([0.0, 0.0, supported_mass_kg(cfg, d) * cfg.gait.gravity_m_s2])
    net_load = np.linalg.norm(load - weight, axis=1)
    pendulum = np.sqrt(np.divide(net_load, d.head_mass_kg * r, out=np.zeros(t.size),
                                 where=r > 0)) / (2 * math.pi)
    motion = np.where(lin.sticking, "no sliding", np.where(~in_contact | ~np.isfinite(normal_share), "",
                      np.where(normal_share > 0.5, "normal", "tangential")))
    return StabilityMap(t, growth, oscillatory_growth, frequency, damping, motion, normal_force,
                        sliding, mu, pendulum, settings, slope_free, coupled)


@dataclass
class CriticalFriction:
    """The smallest ``friction.static`` (with ``friction.dynamic`` at ``dynamic_ratio`` of it)
    at which some instant of the gait is self-excited (a mode grows at >= SELF_EXCITED_GROWTH_1_S,
    the squeak verdict's rule), to ``tolerance``.

    ``value`` is None when the search range does not bracket it: ``status`` then says
    'unstable at the lowest friction searched' or 'stable up to the highest friction
    searched'. ``at_time_s`` and ``frequency_Hz`` are where and at what pitch the first
    instability appears."""
    value: float | None
    status: str
    dynamic_ratio: float
    search: tuple[float, float]
    tolerance: float
    at_time_s: float | None = None
    frequency_Hz: float | None = None

    def summary(self) -> dict:
        return dict(self.__dict__, search=list(self.search))


def scaled_friction(cfg, static: float, ratio: float):
    """``cfg`` with ``friction.static`` at ``static`` and ``friction.dynamic`` at ``ratio`` of it."""
    return cfg.with_values({"friction.static": static, "friction.dynamic": ratio * static})


def critical_friction(config: Mapping | str | None = None, *, overrides=None,
                      gait: Gait | None = None, points: int = DEFAULT_POINTS,
                      tolerance: float = FRICTION_TOLERANCE,
                      search: tuple[float, float] = FRICTION_SEARCH) -> CriticalFriction:
    """The static friction at which squeaking starts, by bisection on the linear map.

    Parameters
    ----------
    config, overrides : as for ``resolve_config``
        The friction law must be ``stribeck``; ``friction.dynamic`` keeps its ratio to
        ``friction.static`` while the search moves ``friction.static``.
    gait : Gait, optional
        Instead of the configured gait.
    points : int
        Instants of the gait at which each map is evaluated.
    tolerance : float
        Width of the final bracket (friction).
    search : (low, high)
        The static frictions searched.

    Returns
    -------
    CriticalFriction
        ``value`` (None when ``search`` does not bracket the onset; ``status`` says why),
        the instant of the gait and the frequency at which it first goes unstable.

    Examples
    --------
    >>> import squeaklab
    >>> squeaklab.critical_friction(points=50).status        # the seed model: no onset
    'unstable at the lowest friction searched'
    """
    cfg = resolve_config(config, overrides)
    fr = cfg.friction
    if fr.law != "stribeck":
        raise SqueaklabError(f"friction.law = {fr.law!r}: the critical friction is searched on "
                             "the stribeck law (coulomb sliding is neutral, none has no friction)")
    if not (isinstance(tolerance, (int, float)) and 0 < tolerance < 1):
        raise ParameterError("tolerance", tolerance, "must be in (0, 1)")
    ratio = dynamic_to_static_ratio(cfg)
    gait = gait if gait is not None else gait_from_config(cfg.gait)
    low, high = search

    def unstable_map(static: float) -> StabilityMap | None:
        m = stability(scaled_friction(cfg, static, ratio), gait=gait, points=points, mechanism=False)
        return m if m.self_excited.any() else None

    if unstable_map(low) is not None:
        return CriticalFriction(None, "unstable at the lowest friction searched", ratio, search, tolerance)
    found = unstable_map(high)
    if found is None:
        return CriticalFriction(None, "stable up to the highest friction searched", ratio, search,
                                tolerance)
    while high - low > tolerance:
        mid = 0.5 * (low + high)
        m = unstable_map(mid)
        if m is None:
            low = mid
        else:
            high, found = mid, m
    i = int(np.nanargmax(np.where(found.self_excited, found.growth_rate_1_s, -np.inf)))
    frequency = None if found.divergent[i] else float(found.frequency_Hz[i])
    return CriticalFriction(high, "found", ratio, search, tolerance, float(found.time_s[i]), frequency)


@dataclass
class DampingCalibration:
    """The support damping at which the design's critical static friction is the target,
    and what it means: the modal damping ratio c / (2 m omega) it gives the tangential
    pendulum mode at the instant that first goes unstable, and at the gait's peak load."""
    damping_N_s_m: float
    target_static_friction: float
    critical: CriticalFriction
    pendulum_frequency_Hz: float
    modal_damping_ratio: float
    peak_load_pendulum_frequency_Hz: float
    peak_load_modal_damping_ratio: float

    def summary(self) -> dict:
        return {k: (v.summary() if isinstance(v, CriticalFriction) else v) for k, v in self.__dict__.items()}


def calibrate_damping(target_static_friction: float = 0.30, config: Mapping | str | None = None, *,
                      overrides=None, gait: Gait | None = None, points: int = DEFAULT_POINTS,
                      tolerance: float = DAMPING_TOLERANCE) -> DampingCalibration:
    """The smallest ``support.damping_N_s_m`` that keeps the whole gait stable with
    ``friction.static`` at the target (``friction.dynamic`` at its base ratio): with it, the
    critical friction is the target. Bisection on log(damping)."""
    if not (isinstance(target_static_friction, (int, float)) and FRICTION_SEARCH[0] < target_static_friction
            < FRICTION_SEARCH[1]):
        raise ParameterError("target_friction", target_static_friction,
                             f"must be in ({FRICTION_SEARCH[0]:g}, {FRICTION_SEARCH[1]:g})")
    cfg = resolve_config(config, overrides)
    if cfg.friction.law != "stribeck":
        raise SqueaklabError(f"friction.law = {cfg.friction.law!r}: calibration needs the stribeck law")
    ratio = dynamic_to_static_ratio(cfg)
    gait = gait if gait is not None else gait_from_config(cfg.gait)
    at_target = scaled_friction(cfg, float(target_static_friction), ratio)

    def stable_with(damping: float) -> bool:
        trial = at_target.with_values({"support.damping_N_s_m": damping})
        return not stability(trial, gait=gait, points=points, mechanism=False).self_excited.any()

    low, high = DAMPING_SEARCH_N_S_M
    if stable_with(low) or not stable_with(high):
        raise SqueaklabError(f"calibrate: no support damping in [{low:g}, {high:g}] N s/m puts the "
                             f"critical friction at {target_static_friction:g}")
    while high / low - 1.0 > tolerance:
        mid = math.sqrt(low * high)
        if stable_with(mid):
            high = mid
        else:
            low = mid
    calibrated = cfg.with_values({"support.damping_N_s_m": high})
    critical = critical_friction(calibrated, gait=gait, points=points)
    mass = derive(cfg).head_mass_kg
    onset_map = stability(scaled_friction(calibrated, critical.value or target_static_friction, ratio),
                          gait=gait, points=points)
    i = _argmax(onset_map.growth_rate_1_s)
    peak = int(np.argmax(onset_map.normal_force_N))

    def zeta(frequency_Hz: float) -> float:
        return high / (2.0 * mass * 2.0 * math.pi * frequency_Hz)

    return DampingCalibration(high, float(target_static_friction), critical,
                              float(onset_map.pendulum_frequency_Hz[i]),
                              zeta(onset_map.pendulum_frequency_Hz[i]),
                              float(onset_map.pendulum_frequency_Hz[peak]),
                              zeta(onset_map.pendulum_frequency_Hz[peak]))








