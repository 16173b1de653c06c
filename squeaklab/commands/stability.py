"""``squeaklab stability``: a config in, its stability map (with, on request, the damping
calibration, the critical friction and its root locus, the modes at given instants and a run's f0
overlaid), and the folder ``report.stability_report`` writes of it."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..base import files
from ..inputs.config import argument
from ..inputs.setup import Setup, prepare
from ..linear.modes import RootLocus, modes_at, root_locus
from ..linear.stability import DEFAULT_POINTS, CriticalFriction, calibrate_damping, scaled_friction, stability
from ..linear.stability import critical_friction as find_critical_friction
from ..report.stability_report import calibration_line, critical_lines, map_lines, mode_lines, write_stability


ROOT_LOCUS_POINTS = 121
ROOT_LOCUS_REACH = 1.6       # the locus runs from the search's low end to this multiple of the onset


def onset_root_locus(setup: Setup, critical: CriticalFriction) -> RootLocus | None:
    """The root locus at the instant that self-excites first, through the critical friction."""
    if critical.value is None or critical.at_time_s is None:
        return None
    top = min(critical.search[1], ROOT_LOCUS_REACH * critical.value)
    frictions = np.linspace(critical.search[0], top, ROOT_LOCUS_POINTS)
    return root_locus(setup, critical.at_time_s, frictions,
                      lambda trial, f: scaled_friction(trial, f, critical.dynamic_ratio), critical.value)


def _run_track(run_path, period_s: float) -> tuple:
    """(time in the cycle, f0) of the sounding frames of the run in ``run_path``."""
    from ..analysis.compare import f0_of_run
    from ..simulation.result import load_result

    sounding = f0_of_run(load_result(run_path), Path(run_path).stem)
    return sounding.time_s % period_s, sounding.f0_Hz


def stability_report(source=None, *, overrides=None, out, points: int = DEFAULT_POINTS,
                     run_path=None, critical_friction: bool = False,
                     target_static_friction: float | None = None, modes_at_s=(), overwrite: bool = False,
                     progress=None):
    """``squeaklab stability``: the map of the config ``source`` with ``overrides`` (with the
    calibrated damping when ``target_static_friction`` is given), optionally the critical friction
    with its root locus, every mode at the instants ``modes_at_s``, and the f0 of the run in
    ``run_path`` overlaid, written to ``out``; ``progress(done, total, stage)`` after each stage.
    Returns (folder, summary lines)."""
    stages = ["map", *(["damping calibration"] if target_static_friction is not None else []),
              *(["critical friction"] if critical_friction and target_static_friction is None else []),
              *(["root locus"] if critical_friction or target_static_friction is not None else []),
              *(["modes"] if modes_at_s else []), "files"]

    def stage(name: str) -> None:
        if progress is not None:
            progress(stages.index(name), len(stages), name)

    setup = prepare(source, overrides)
    cfg = setup.config
    # the gait is periodic: an instant past the cycle is that instant of the next one
    asked = [argument("modes_at_s", t, low=0.0, high=1e6, unit="s") for t in modes_at_s or ()]
    instants = [t % setup.gait.period_s for t in asked]
    files.check_output(out, overwrite=overwrite, folder=True,
                       inputs=[p for p in (source if isinstance(source, (str, Path)) else None,
                                           run_path) if p is not None])
    track = _run_track(run_path, cfg.gait.period_s) if run_path is not None else None
    lines = []
    calibration = None
    if target_static_friction is not None:
        stage("damping calibration")
        calibration = calibrate_damping(target_static_friction, setup, points=points)
        setup = setup.with_values({"support.damping_N_s_m": calibration.damping_N_s_m})
        lines.append(calibration_line(calibration))
    stage("map")
    m = stability(setup, points=points)
    if critical_friction and calibration is None:
        stage("critical friction")
    critical = calibration.critical if calibration else (find_critical_friction(setup, points=points)
                                                         if critical_friction else None)
    lines += map_lines(m.summary())
    if critical is not None and calibration is None:
        lines += critical_lines(critical)
    if critical is not None:
        stage("root locus")
    locus = onset_root_locus(setup, critical) if critical is not None else None
    if instants:
        stage("modes")
    modes = modes_at(setup, instants) if instants else None
    lines += mode_lines(modes or [], asked, setup.gait.period_s)
    stage("files")
    path = write_stability(m, out, critical=critical, calibration=calibration, run_track=track,
                           modes=modes, locus=locus, overwrite=overwrite)
    if progress is not None:
        progress(len(stages), len(stages), "done")
    return path, lines
