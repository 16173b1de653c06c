"""Run the head-in-cup model over gait cycles: the friendly layer around the compiled core.

``simulate`` validates its arguments, checks the memory the run needs, builds the start
state, drives the compiled integrator window by window (for progress and interrupts) and
packs the samples into a ``Result`` along ``schema.RESULT_ARRAYS``.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from collections.abc import Callable, Mapping

import numpy as np

from .. import __version__
from ..base.budget import check_memory
from ..base.errors import IntegrationError, ParameterError
from ..core import layout as L
from ..inputs.config import Config, argument
from ..inputs.bodies import MAX_START_SPEED_M_S, vector_argument
from ..inputs.gait import Gait
from ..inputs.setup import Setup, min_step_s, prepare
from .result import Result
from .schema import COLUMNS_PER_SAMPLE, SCHEMA_VERSION, arrays_for

ProgressCallback = Callable[[float, float, int], None]   # (simulated s, total s, accepted steps)

PROGRESS_WINDOWS = 200
INITIAL_STEP_S = 1e-7
MAX_LOGGED_ONSETS = 64
MAX_START_PENETRATION_M = 10e-6    # deeper than a 10 kN static Hertz contact of any ceramic head
MAX_START_TIME_S = 1e6

_FAILURES = {
    L.STATUS_STEP_UNDERFLOW: "the step size fell below {min_step:.1e} s (too stiff there: a larger "
                             "friction.v0_m_s or contact.impact_velocity_floor_m_s, or a looser "
                             "solver.rtol, helps)",
    L.STATUS_NON_FINITE: "the state became non-finite (NaN or inf)",
    L.STATUS_STEP_BUDGET: "the step budget solver.max_steps = {max_steps} was used up; raise it",
}


@dataclass
class _Start:
    time_s: float
    position_m: np.ndarray
    velocity_m_s: np.ndarray
    impact_velocity_m_s: float
    body_state: np.ndarray          # the body's entries of y (none for a rigid stem)

    @property
    def y(self) -> np.ndarray:
        """The model's state (core.layout Y_*)."""
        return np.concatenate([self.position_m, self.velocity_m_s, self.body_state])


def _run_length(setup: Setup, start_time_s, duration_s) -> tuple[float, int]:
    """Start time and number of output samples (the first at the start time)."""
    cfg = setup.config
    fs = cfg.solver.sample_rate_Hz
    t0 = argument("start_time_s", start_time_s, low=0.0, high=MAX_START_TIME_S, unit="s")
    if duration_s is None:
        duration = cfg.gait.cycles * setup.gait.period_s
    else:
        duration = argument("duration_s", duration_s, low=1.0 / fs, high=100.0 * 3600, unit="s")
    n_out = int(math.floor(duration * fs + 1e-9)) + 1
    check_memory(n_out * (L.N_OUT + COLUMNS_PER_SAMPLE) * 8,
                 f"a run of {duration:g} s at {fs:g} Hz ({n_out:,} samples)",
                 cfg.resources.memory_budget_MiB,
                 "run fewer gait.cycles, a shorter duration or a lower solver.sample_rate_Hz")
    return t0, n_out


def _start_state(setup: Setup, t0: float, position, velocity, impact_velocity, stem_position=None,
                 stem_velocity=None) -> _Start:
    cfg, body = setup.config, setup.body
    clearance = cfg.implant.radial_clearance_m
    load = setup.gait.load_cup_N(t0)
    if position is not None:
        position = vector_argument("initial_position_m", position, clearance + MAX_START_PENETRATION_M, "m")
    elif cfg.solver.initial_state == "equilibrium":     # at rest under the load, frictionless
        position = body.steady_sliding_state(setup.model, load, np.zeros(3))[1][:3]
    else:
        position = np.zeros(3)
    velocity = (np.zeros(3) if velocity is None
                else vector_argument("initial_velocity_m_s", velocity, MAX_START_SPEED_M_S, "m/s"))
    if impact_velocity is not None:
        impact = argument("initial_impact_velocity_m_s", impact_velocity, low=0.0, high=MAX_START_SPEED_M_S,
                          unit="m/s", open_low=True)
    elif np.linalg.norm(position) > clearance:
        # a start inside a contact has no impact to take delta-dot(-) from: use the reference
        impact = cfg.contact.reference_impact_velocity_m_s
    else:   # unused until the first onset sets it
        impact = cfg.contact.impact_velocity_floor_m_s
    return _Start(t0, position, velocity, float(impact),
                  body.start_state(load, position, stem_position, stem_velocity))


@dataclass
class _Integration:
    """What the compiled integrator leaves behind."""
    out: np.ndarray
    state: np.ndarray
    counters: np.ndarray
    onsets: np.ndarray
    settings: np.ndarray
    wall_s: float


def _integrate(setup: Setup, start: _Start, n_out: int, progress: ProgressCallback | None) -> _Integration:
    """Drive the compiled integrator over the run in PROGRESS_WINDOWS windows."""
    from ..core.integrator import METHODS, advance, loop_arrays

    cfg = setup.config
    fs = cfg.solver.sample_rate_Hz
    t0 = start.time_s
    t_end = t0 + (n_out - 1) / fs
    settings = setup.settings.copy()
    if settings[L.SET_MIN_STEP_S] <= 0.0:
        settings[L.SET_MIN_STEP_S] = min_step_s(t_end)
    settings[L.SET_FIRST_SAMPLE_S] = t0
    settings[L.SET_SAMPLE_RATE_HZ] = fs
    problem = setup.problem._replace(settings=settings)
    y = start.y
    state = np.zeros(L.STATE_Y + y.size)
    state[L.STATE_T] = t0
    state[L.STATE_Y:L.STATE_Y + y.size] = y
    state[L.STATE_H] = min(INITIAL_STEP_S, cfg.solver.max_step_s)
    state[L.STATE_IMPACT_VELOCITY] = start.impact_velocity_m_s
    counters = np.zeros(L.N_COUNTERS, dtype=np.int64)
    counters[L.COUNT_MAX_STEPS] = cfg.solver.max_steps
    onsets = np.zeros((MAX_LOGGED_ONSETS, L.N_ONSET))
    out = np.empty((n_out, L.N_OUT))

    wall_start = time.perf_counter()
    # progress checkpoints; a zero-length run makes one call that writes sample 0
    checkpoints = np.linspace(t0, t_end, PROGRESS_WINDOWS + 1)[1:] if t_end > t0 else [t0]
    method = METHODS[cfg.solver.method]
    work, step = loop_arrays(method, problem.body)
    for t_stop in checkpoints:
        advance(state, counters, onsets, t_stop, t_end, problem, out, method, work, step)
        if progress is not None:
            progress(float(state[L.STATE_T]) - t0, t_end - t0, int(counters[L.COUNT_ACCEPTED]))
        if counters[L.COUNT_STATUS] != L.STATUS_RUNNING:
            break
    return _Integration(out, state, counters, onsets, settings, time.perf_counter() - wall_start)


def edge_reached(out: np.ndarray) -> bool:
    """Whether any sample of the run's table had the liner's edge carry part of the contact."""
    return bool(out.shape[0]) and bool(np.any(out[:, L.OUT_EV + L.EV_EDGE_SHARE] > 0.0))


def _arrays(out: np.ndarray, time_s: np.ndarray, setup: Setup) -> dict[str, np.ndarray]:
    """The result arrays along the schema (copies: the sample table is freed on return)."""
    arrays = {}
    specs = arrays_for(setup.body, setup.config.friction.law, edge_reached(out))
    for spec in specs:
        if spec.column is not None:
            block = out[:, spec.column] if spec.width == 1 else out[:, spec.column:spec.column + spec.width]
            arrays[spec.name] = np.ascontiguousarray(block)
    arrays["time_s"] = time_s
    arrays["gait_angles_deg"] = setup.gait.angles(time_s)
    if setup.film is not None:            # the film of the run's own load and angular velocity
        film = setup.film.of(arrays["load_N"], arrays["angular_velocity_rad_s"])
        arrays["film_thickness_m"], arrays["film_ratio"] = film.film_thickness_m, film.film_ratio
    return {spec.name: arrays[spec.name] for spec in specs}


def _onset_record(start: _Start, run: _Integration, floor: float) -> dict:
    count = int(run.counters[L.COUNT_CONTACT_ONSETS])
    logged = run.onsets[:min(count, MAX_LOGGED_ONSETS)]
    return {
        "initial_m_s": start.impact_velocity_m_s,
        "floor_m_s": floor,
        "first_onset_m_s": float(logged[0, L.ONSET_IMPACT_VELOCITY_M_S]) if count else None,
        "in_force_at_end_m_s": float(run.state[L.STATE_IMPACT_VELOCITY]),
        "onset_count": count,
        "onsets": [{"time_s": float(row[L.ONSET_TIME_S]),
                    "approach_m_s": float(row[L.ONSET_APPROACH_M_S]),
                    "used_m_s": float(row[L.ONSET_IMPACT_VELOCITY_M_S])} for row in logged],
        "note": f"onsets in order (the first {MAX_LOGGED_ONSETS} are listed); approach_m_s is the "
                "normal velocity at the located onset, used_m_s the delta-dot(-) of that "
                "contact (floored)",
    }


def _failure(setup: Setup, run: _Integration) -> str | None:
    """Why the integration stopped early, in a sentence, or None when it finished."""
    status = int(run.counters[L.COUNT_STATUS])
    if status == L.STATUS_DONE:
        return None
    why = _FAILURES[status].format(min_step=run.settings[L.SET_MIN_STEP_S],
                                   max_steps=setup.config.solver.max_steps)
    return (f"integration stopped at t = {run.state[L.STATE_T]:.6f} s after "
            f"{int(run.counters[L.COUNT_ACCEPTED])} accepted steps: {why}")


def _metadata(setup: Setup, start: _Start, n_out: int, run: _Integration, failure: str | None) -> dict:
    cfg, gait = setup.config, setup.gait
    fs = cfg.solver.sample_rate_Hz
    return {
        "squeaklab_version": __version__,
        "schema_version": SCHEMA_VERSION,
        "config": cfg.as_dict(),
        "derived": setup.derived.as_dict(),
        "gait": {"name": gait.name, "period_s": gait.period_s, "load_frame": gait.load_frame,
                 "rotation_model": gait.rotation_model,
                 "angular_velocity_override_rad_s": None if gait.angular_velocity_rad_s is None
                 else list(map(float, gait.angular_velocity_rad_s)),
                 "rotation_convention": "R = Rx(flexion) Ry(abduction) Rz(-internal rotation), "
                                        "ISB hip x-y'-z''; pelvis frame x medial, y anterior, "
                                        "z superior"},
        "start_time_s": start.time_s,
        "duration_s": (n_out - 1) / fs,
        "sample_rate_Hz": fs,
        "initial_position_m": list(map(float, start.position_m)),
        "initial_velocity_m_s": list(map(float, start.velocity_m_s)),
        "impact_velocity_m_s": _onset_record(start, run, cfg.contact.impact_velocity_floor_m_s),
        "contact_onsets": int(run.counters[L.COUNT_CONTACT_ONSETS]),
        "solver_method": cfg.solver.method,
        "accepted_steps": int(run.counters[L.COUNT_ACCEPTED]),
        "rejected_steps": int(run.counters[L.COUNT_REJECTED]),
        "jacobian_evaluations": int(run.counters[L.COUNT_JACOBIANS]),
        "lu_factorizations": int(run.counters[L.COUNT_FACTORIZATIONS]),
        "explicit_steps": int(run.counters[L.COUNT_EXPLICIT_STEPS]),
        "implicit_steps": int(run.counters[L.COUNT_IMPLICIT_STEPS]),
        "method_switches": int(run.counters[L.COUNT_SWITCHES]),
        "wall_time_s": run.wall_s,
        "complete": failure is None,
        "status": L.STATUS_NAMES[int(run.counters[L.COUNT_STATUS])],
        "failure": failure,
    }


def simulate(config: Mapping | str | Config | Setup | None = None, *, overrides=None, gait: Gait | None = None,
             initial_position_m=None, initial_velocity_m_s=None,
             initial_impact_velocity_m_s: float | None = None, initial_stem_position_m=None,
             initial_stem_velocity_m_s=None, start_time_s: float = 0.0,
             duration_s: float | None = None, progress: ProgressCallback | None = None) -> Result:
    """Integrate the head's translation over the configured gait cycles.

    Parameters
    ----------
    config : dict, path to a TOML file, Config, Setup, or None
        Partial or complete config (see ``squeaklab config``); missing keys take defaults. A
        ``Setup`` (``squeaklab.prepare``) is run as it is, its arrays included.
    overrides : list of ``"section.key=value"`` or dict ``{"section.key": value}``
    gait : Gait, optional
        Use this gait instead of the configured one (e.g. ``Gait.steady(...)`` for checks).
    initial_position_m, initial_velocity_m_s : 3-vectors, optional
        Start here instead of ``solver.initial_state`` (within the clearance plus 10 µm;
        at most 10 m/s).
    initial_impact_velocity_m_s : float, optional
        delta-dot(-) for a start already in contact, m/s; default
        ``contact.reference_impact_velocity_m_s``.
    initial_stem_position_m, initial_stem_velocity_m_s : vectors, optional
        With ``stem.model = "compliant"``: the stem body's start (3-vectors) instead of at rest
        where its spring carries the initial load; with a structure (``"beam"``, ``"matrices"``):
        its m modal coordinates and their rates (``Setup.reduction``), instead of at rest under
        the initial load.
    start_time_s : float
        Time in the gait at which the run starts (the initial state applies there), s.
    duration_s : float, optional
        Simulated time, s; default ``gait.cycles * gait.period_s``.
    progress : callable(simulated_s, total_s, accepted_steps), optional
        Called after each of 200 windows of the run.

    Returns
    -------
    Result
        Arrays sampled at ``solver.sample_rate_Hz`` from ``start_time_s`` (see
        ``simulation.schema.RESULT_ARRAYS``) and the run's metadata.

    Raises
    ------
    IntegrationError
        The integration failed (step-size underflow, non-finite state, step budget); it
        holds the partial Result as ``.result``.
    ParameterError, ConfigError
        A bad argument or config value, named in the message.

    Examples
    --------
    >>> import squeaklab
    >>> run = squeaklab.simulate({"gait": {"period_s": 0.01}})
    >>> run.complete, run.time_s.size
    (True, 2001)
    """
    setup = prepare(config, overrides, gait)
    if progress is not None and not callable(progress):
        raise ParameterError("progress", progress, "must be callable(simulated_s, total_s, steps) or None")
    t0, n_out = _run_length(setup, start_time_s, duration_s)
    start = _start_state(setup, t0, initial_position_m, initial_velocity_m_s, initial_impact_velocity_m_s,
                         initial_stem_position_m, initial_stem_velocity_m_s)
    run = _integrate(setup, start, n_out, progress)
    failure = _failure(setup, run)
    n_done = int(run.counters[L.COUNT_NEXT_SAMPLE])
    time_s = t0 + np.arange(n_done) / setup.config.solver.sample_rate_Hz
    arrays = _arrays(run.out[:n_done], time_s, setup)
    run.out = None        # the sample table is the run's largest allocation: free it now
    result = Result(arrays, _metadata(setup, start, n_out, run, failure))
    result.metadata["edge_contact"] = "edge_force_share" in arrays      # which arrays a file of it holds
    result.config, result.derived = setup.config, setup.derived
    if failure is not None:
        raise IntegrationError(failure, result)
    return result
