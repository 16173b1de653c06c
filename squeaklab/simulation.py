"""Run the head-in-cup model over gait cycles: the friendly layer around the compiled core."""
from __future__ import annotations

import math
import sys
import time
from typing import Callable, Mapping

import numpy as np

from . import __version__
from .config import resolve_config
from .errors import IntegrationError
from .gait import Gait, gait_from_config
from .materials import compliance
from .results import Result

ProgressCallback = Callable[[float, float, int], None]   # (simulated s, total s, accepted steps)

PROGRESS_WINDOWS = 200
INITIAL_STEP_S = 1e-7

_CONTACT_CODES = {"hertz": 0, "lankarani-nikravesh": 1, "hunt-crossley": 2, "flores": 3}
_FRICTION_CODES = {"none": 0, "coulomb": 1, "stribeck": 2}


def contact_stiffness(head_radius_m: float, cup_radius_m: float, sigma_head: float,
                      sigma_cup: float) -> float:
    """K of eq. 19 for a ball in a conforming socket, N/m^1.5."""
    return 4.0 / (3.0 * (sigma_head + sigma_cup)) * math.sqrt(
        head_radius_m * cup_radius_m / (cup_radius_m - head_radius_m))


def derived_quantities(cfg: Mapping) -> dict:
    """Mass, inertia, stiffness and Hertz constants that follow from a resolved config."""
    imp = cfg["implant"]
    rb, c = imp["head_radius_m"], imp["radial_clearance_m"]
    rc = rb + c
    sigma = compliance(imp["youngs_modulus_Pa"], imp["poisson_ratio"])
    mass = imp["head_mass_kg"]
    return {
        "head_mass_kg": mass,
        "head_inertia_kg_m2": 0.4 * mass * rb * rb,
        "cup_radius_m": rc,
        "contact_stiffness_N_m1_5": contact_stiffness(rb, rc, sigma, sigma),
        "effective_radius_m": rb * rc / (rc - rb),
        "effective_modulus_Pa": 1.0 / (2.0 * sigma),
    }


def model_vector(cfg: Mapping) -> np.ndarray:
    """Pack a resolved config into the core's parameter array (core.layout)."""
    from .core import layout as L

    d = derived_quantities(cfg)
    model = np.zeros(L.N_MODEL)
    model[L.MASS_KG] = d["head_mass_kg"]
    model[L.HEAD_RADIUS_M] = cfg["implant"]["head_radius_m"]
    model[L.CLEARANCE_M] = cfg["implant"]["radial_clearance_m"]
    model[L.STIFFNESS_N_M15] = d["contact_stiffness_N_m1_5"]
    model[L.CONTACT_LAW] = _CONTACT_CODES[cfg["contact"]["model"]]
    model[L.RESTITUTION] = cfg["contact"]["restitution"]
    model[L.IMPACT_VELOCITY_FLOOR_M_S] = cfg["contact"]["impact_velocity_floor_m_s"]
    model[L.FRICTION_LAW] = _FRICTION_CODES[cfg["friction"]["law"]]
    model[L.MU_STATIC] = cfg["friction"]["static"]
    model[L.MU_DYNAMIC] = cfg["friction"]["dynamic"]
    model[L.V0_M_S] = cfg["friction"]["v0_m_s"]
    model[L.XI_S_M] = cfg["friction"]["xi_s_m"]
    model[L.GRAVITY_M_S2] = cfg["gait"]["gravity_m_s2"]
    model[L.INERTIA_KG_M2] = d["head_inertia_kg_m2"]
    model[L.EFFECTIVE_RADIUS_M] = d["effective_radius_m"]
    model[L.EFFECTIVE_MODULUS_PA] = d["effective_modulus_Pa"]
    return model


def _equilibrium_position(cfg, gait: Gait, t0: float) -> np.ndarray:
    """Head centre at rest under the load and gravity at t0, frictionless static balance."""
    d = derived_quantities(cfg)
    net = gait.load_cup_N(t0) - np.array([0.0, 0.0, d["head_mass_kg"] * cfg["gait"]["gravity_m_s2"]])
    magnitude = float(np.linalg.norm(net))
    if magnitude == 0.0:
        return np.zeros(3)
    penetration = (magnitude / d["contact_stiffness_N_m1_5"]) ** (2.0 / 3.0)
    return net / magnitude * (cfg["implant"]["radial_clearance_m"] + penetration)


_FAILURES = {
    2: "the step size fell below {min_step:.1e} s (too stiff there: a larger friction.v0_m_s "
       "or contact.impact_velocity_floor_m_s, or a looser solver.rtol, helps)",
    3: "the state became non-finite (NaN or inf)",
    4: "the step budget solver.max_steps = {max_steps} was used up; raise it",
}


def simulate(config: Mapping | str | None = None, *, overrides=None, gait: Gait | None = None,
             initial_position_m=None, initial_velocity_m_s=None,
             initial_impact_velocity_m_s: float | None = None, start_time_s: float = 0.0,
             duration_s: float | None = None, progress: ProgressCallback | None = None) -> Result:
    """Integrate the head's translation over the configured gait cycles.

    Parameters
    ----------
    config : dict, path to a TOML file, or None
        Partial or complete config (see ``squeaklab config``); missing keys take defaults.
    overrides : list of ``"section.key=value"`` or dict ``{"section.key": value}``
    gait : Gait, optional
        Use this gait instead of the configured one (e.g. ``Gait.steady(...)`` for checks).
    initial_position_m, initial_velocity_m_s : 3-vectors, optional
        Start here instead of ``solver.initial_state``.
    initial_impact_velocity_m_s : float, optional
        delta-dot(-) for a start already in contact; default
        ``contact.reference_impact_velocity_m_s``.
    start_time_s : float
        Time in the gait at which the run starts (the initial state applies there).
    duration_s : float, optional
        Simulated time; default ``gait.cycles * gait.period_s``.
    progress : callable(simulated_s, total_s, accepted_steps), optional

    Returns
    -------
    Result
        Arrays sampled at ``solver.sample_rate_Hz`` from ``start_time_s``; raises IntegrationError
        (holding the partial Result) when the integration fails.

    Examples
    --------
    >>> import squeaklab
    >>> run = squeaklab.simulate({"gait": {"cycles": 1}})        # doctest: +SKIP
    >>> run.penetration_m.max()                                  # doctest: +SKIP
    """
    from . import core
    from .core import layout as L

    cfg = resolve_config(config, overrides)
    gait = gait if gait is not None else gait_from_config(cfg["gait"])
    model = model_vector(cfg)
    solver = cfg["solver"]
    period = gait.period_s
    table, knots_per_s = gait.forcing_table()
    duration = duration_s if duration_s is not None else cfg["gait"]["cycles"] * period
    fs = solver["sample_rate_Hz"]
    n_out = int(math.floor(duration * fs + 1e-9)) + 1
    t0 = float(start_time_s)
    t_end = t0 + (n_out - 1) / fs

    state = np.zeros(L.N_STATE)
    state[L.STATE_T] = t0
    if initial_position_m is not None:
        position = np.asarray(initial_position_m, dtype=float)
    elif solver["initial_state"] == "equilibrium":
        position = _equilibrium_position(cfg, gait, t0)
    else:
        position = np.zeros(3)
    # A start inside a contact has no impact to take delta-dot(-) from: use the reference.
    # Out of contact it is unused until the first onset sets it.
    in_contact = np.linalg.norm(position) > cfg["implant"]["radial_clearance_m"]
    impact_velocity = (cfg["contact"]["reference_impact_velocity_m_s"] if in_contact
                       else model[L.IMPACT_VELOCITY_FLOOR_M_S])
    if initial_impact_velocity_m_s is not None:
        impact_velocity = float(initial_impact_velocity_m_s)
    state[L.STATE_Y:L.STATE_Y + 3] = position
    if initial_velocity_m_s is not None:
        state[L.STATE_Y + 3:L.STATE_Y + 6] = np.asarray(initial_velocity_m_s, dtype=float)
    state[L.STATE_H] = min(INITIAL_STEP_S, solver["max_step_s"])
    state[L.STATE_IMPACT_VELOCITY] = impact_velocity
    initial_impact_velocity = impact_velocity

    settings = np.zeros(L.N_SETTINGS)
    settings[L.SET_RTOL] = solver["rtol"]
    settings[L.SET_ATOL_POSITION] = solver["atol_position_m"]
    settings[L.SET_ATOL_VELOCITY] = solver["atol_velocity_m_s"]
    settings[L.SET_MAX_STEP_S] = solver["max_step_s"]
    settings[L.SET_MIN_STEP_S] = max(1e-15, 64 * sys.float_info.epsilon * t_end)
    counters = np.zeros(L.N_COUNTERS, dtype=np.int64)
    counters[L.COUNT_MAX_STEPS] = solver["max_steps"]

    out = np.empty((n_out, L.N_OUT))
    wall_start = time.perf_counter()
    # progress checkpoints; a zero-length run makes one call that writes sample 0
    checkpoints = np.linspace(t0, t_end, PROGRESS_WINDOWS + 1)[1:] if t_end > t0 else [t0]
    for t_stop in checkpoints:
        core.integrate(state, counters, t_stop, t_end, model, table, knots_per_s, settings,
                       out, t0, fs)
        if progress is not None:
            progress(float(state[L.STATE_T]) - t0, t_end - t0, int(counters[L.COUNT_ACCEPTED]))
        if counters[L.COUNT_STATUS] != L.STATUS_RUNNING:
            break
    wall = time.perf_counter() - wall_start

    status = int(counters[L.COUNT_STATUS])
    n_done = int(counters[L.COUNT_NEXT_SAMPLE])
    failure = None
    if status != L.STATUS_DONE:
        why = _FAILURES[status].format(min_step=settings[L.SET_MIN_STEP_S],
                                       max_steps=solver["max_steps"])
        failure = (f"integration stopped at t = {state[L.STATE_T]:.6f} s after "
                   f"{int(counters[L.COUNT_ACCEPTED])} accepted steps: {why}")
    out = out[:n_done]
    time_s = t0 + np.arange(n_done) / fs
    ev = L.OUT_EV

    def cols(start, width=3):
        block = out[:, start:start + width] if width > 1 else out[:, start]
        return np.ascontiguousarray(block)   # a copy: the sample table is freed on return

    arrays = {
        "time_s": time_s,
        "position_m": cols(L.OUT_POSITION),
        "velocity_m_s": cols(L.OUT_VELOCITY),
        "acceleration_m_s2": cols(ev + L.EV_ACCELERATION),
        "penetration_m": cols(ev + L.EV_PENETRATION, 1),
        "normal_force_N": cols(ev + L.EV_NORMAL_FORCE, 1),
        "friction_force_N": cols(ev + L.EV_FRICTION),
        "sliding_velocity_m_s": cols(ev + L.EV_SLIDING_VELOCITY),
        "contact_normal": cols(ev + L.EV_NORMAL),
        "load_N": cols(ev + L.EV_LOAD),
        "angular_velocity_rad_s": cols(ev + L.EV_OMEGA),
        "moment_Nm": cols(L.OUT_MOMENT),
        "contact_radius_m": cols(L.OUT_CONTACT_RADIUS, 1),
        "contact_pressure_Pa": cols(L.OUT_CONTACT_PRESSURE, 1),
        "penetration_rate_m_s": cols(ev + L.EV_PENETRATION_RATE, 1),
        "impact_velocity_m_s": cols(L.OUT_IMPACT_VELOCITY, 1),
        "gait_angles_deg": gait.angles(time_s),
    }
    impact_values = np.unique(arrays["impact_velocity_m_s"])
    metadata = {
        "squeaklab_version": __version__,
        "config": cfg,
        "derived": derived_quantities(cfg),
        "gait": {"name": gait.name, "period_s": period, "load_frame": gait.load_frame,
                 "rotation_model": gait.rotation_model,
                 "angular_velocity_override_rad_s": None if gait.angular_velocity_rad_s is None
                 else list(map(float, gait.angular_velocity_rad_s)),
                 "rotation_convention": "R = Rx(flexion) Ry(abduction) Rz(-internal rotation), "
                                        "ISB hip x-y'-z''; pelvis frame x medial, y anterior, "
                                        "z superior"},
        "start_time_s": t0,
        "duration_s": t_end - t0,
        "sample_rate_Hz": fs,
        "initial_position_m": list(map(float, position)),
        "impact_velocity_m_s": {"initial": initial_impact_velocity,
                                "floor": float(model[L.IMPACT_VELOCITY_FLOOR_M_S]),
                                "values_in_use": [float(v) for v in impact_values[:20]],
                                "distinct_values": int(impact_values.size)},
        "contact_onsets": int(counters[L.COUNT_CONTACT_ONSETS]),
        "accepted_steps": int(counters[L.COUNT_ACCEPTED]),
        "rejected_steps": int(counters[L.COUNT_REJECTED]),
        "wall_time_s": wall,
        "complete": failure is None,
        "failure": failure,
    }
    result = Result(arrays, metadata)
    if failure is not None:
        raise IntegrationError(failure, result)
    return result
