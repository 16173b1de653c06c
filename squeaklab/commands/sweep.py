"""``squeaklab sweep``: the options in, the sweep's spec built and run (``sweep.run``)."""
from __future__ import annotations

from ..sweep.run import DEFAULT_FRICTION_TOLERANCE, CriticalSearch, SweepOutcome, run_sweep
from ..sweep.spec import build_spec


def sweep_from_options(source=None, overrides=None, params=None, spec=None, out=None, *, yes: bool = False,
                       critical_friction: bool = False, friction_range: str = "0.02:0.6",
                       tolerance: float = DEFAULT_FRICTION_TOLERANCE, critical_method: str = "linear",
                       executor: str = "process", workers: int | None = None, scheduler: str | None = None,
                       keep_runs: bool = False, progress=None) -> SweepOutcome:
    """``squeaklab sweep``: ``build_spec`` of the config ``source`` with ``overrides``, the
    ``params`` axes and the ``spec`` file, then ``run_sweep`` into ``out``; with
    ``critical_friction``, the search of ``CriticalSearch.parse(friction_range, tolerance,
    critical_method)`` (checked even without it, so a typo is never silently ignored)."""
    sweep = build_spec(source, overrides, params, spec, yes=yes)
    search = CriticalSearch.parse(friction_range, tolerance, critical_method)
    return run_sweep(sweep, out, executor=executor, workers=workers, scheduler=scheduler, keep_runs=keep_runs,
                     critical=search if critical_friction else None, progress=progress)
