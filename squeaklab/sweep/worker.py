"""What runs on a worker: one case in, one row out. Top-level functions, so that a process
pool or a dask worker can import them; the simulation is imported inside."""
from __future__ import annotations

import os
import time

from ..analysis.run_analysis import DesignMetrics
from ..analysis.squeak import SqueakRow

# what a case adds beside its squeak answer and design numbers
RUN_COLUMNS = ("accepted_steps", "simulate_wall_s", "wall_s", "error")
# the one place a sweep's result columns are named: the typed results' fields, in order
RESULT_COLUMNS = (*SqueakRow.field_names(), *DesignMetrics.field_names(), *RUN_COLUMNS)
THREAD_VARIABLES = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def _die_with_the_parent() -> None:
    """A worker process ends when the sweep that started it does, however it ends (kill -9
    included: Linux sends us SIGTERM then), and leaves Ctrl-C to it."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGTERM)          # PR_SET_PDEATHSIG
    except (OSError, AttributeError):          # not Linux: workers end when their pipe closes
        pass
    if os.getppid() == 1:                      # the parent died before we got here
        os._exit(0)


def init_worker(in_own_process: bool = True) -> None:
    """Once per worker process: one thread each (the workers are the parallelism), the compile
    cache loaded by a 1 ms run, so no case pays for it; a pool worker also dies with its parent."""
    if in_own_process:
        _die_with_the_parent()
    for variable in THREAD_VARIABLES:
        os.environ.setdefault(variable, "1")
    import squeaklab
    from ..analysis.squeak import squeak_summary

    try:
        squeak_summary(squeaklab.simulate({"gait": {"period_s": 0.06}}))
    except Exception:          # noqa: BLE001  (warming up only; a real case reports its own errors)
        pass


def run_case(job: dict) -> dict:
    """Simulate and summarise one case: ``job`` holds index, config, config_hash and
    run_path (where to keep the result, or None). Never raises for a case's own failure:
    the error is part of the returned row."""
    from ..analysis.run_analysis import design_metrics
    from ..analysis.squeak import analyze_run_squeak
    from ..analysis.vibration import vibration_of_run
    from ..base.errors import IntegrationError, SqueaklabError
    from ..simulation.driver import simulate

    start = time.perf_counter()
    row: dict = {}
    error = ""
    try:
        run = simulate(job["config"])
        vibration = vibration_of_run(run)
        summary = analyze_run_squeak(run, vibration).summary
        row.update(summary.row().as_dict())
        row.update(design_metrics(run, vibration).as_dict())
        row["accepted_steps"] = run.metadata["accepted_steps"]
        row["simulate_wall_s"] = run.metadata["wall_time_s"]
        if job.get("run_path"):
            run.save(job["run_path"], overwrite=True)
    except IntegrationError as exc:
        error = str(exc)
        row["accepted_steps"] = exc.result.metadata.get("accepted_steps")
    except SqueaklabError as exc:
        error = str(exc)
    except Exception as exc:  # noqa: BLE001  (one failing case must not stop a thousand others)
        error = f"{type(exc).__name__}: {exc}"
    row["wall_s"] = time.perf_counter() - start
    row["error"] = error
    return {"index": job["index"], "config_hash": job["config_hash"], "row": row,
            "host": os.uname().nodename, "pid": os.getpid()}
