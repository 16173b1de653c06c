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
    except Exception:
        pass


class _Reporter:
    """Writes the simulated fraction of a running case to ``path`` about once a second, for the
    sweep's progress line (best effort: a worker without the sweep's folder just skips it)."""

    def __init__(self, path: str | None):
        self.path, self.last = path, 0.0

    def __call__(self, simulated_s: float, total_s: float, steps: int) -> None:
        now = time.monotonic()
        if self.path is None or now - self.last < 1.0:
            return
        self.last = now
        try:
            with open(self.path, "w") as fh:
                fh.write(f"{simulated_s / total_s if total_s > 0 else 1.0:.4f}")
        except OSError:
            self.path = None


def running_fraction(path) -> float | None:
    """What a running case's reporter last wrote (None when nothing yet)."""
    try:
        return min(1.0, max(0.0, float(open(path).read())))
    except (OSError, ValueError):
        return None


def run_case(job: dict) -> dict:
    """Simulate and summarize one case: ``job`` holds index, config, config_hash, run_path
    (where to keep the result, or None) and progress_path (where to say how far it is, or
    None). Never raises for a case's own failure: the error is part of the returned row."""
    from ..analysis.run_analysis import design_metrics
    from ..analysis.squeak import analyze_run_squeak
    from ..analysis.vibration import vibration_of_run
    from ..base.errors import IntegrationError, SqueaklabError
    from ..simulation.driver import simulate

    start = time.perf_counter()
    row: dict = {}
    error = ""
    try:
        run = simulate(job["config"], progress=_Reporter(job.get("progress_path")))
        vibration = vibration_of_run(run)
        summary = analyze_run_squeak(run, vibration).summary
        row.update(summary.row().as_dict())
        row.update(design_metrics(run, vibration, squeak_summary=summary).as_dict())
        row["accepted_steps"] = run.metadata["accepted_steps"]
        row["simulate_wall_s"] = run.metadata["wall_time_s"]
        if job.get("run_path"):
            run.save(job["run_path"], overwrite=True)
    except IntegrationError as exc:
        error = str(exc)
        row["accepted_steps"] = exc.result.metadata.get("accepted_steps")
    except SqueaklabError as exc:
        error = str(exc)
    except Exception as exc:
        error = f"{type(exc).__name__}: {exc}"
    row["wall_s"] = time.perf_counter() - start
    row["error"] = error
    if job.get("progress_path"):
        try:
            os.unlink(job["progress_path"])
        except OSError:
            pass
    return {"index": job["index"], "config_hash": job["config_hash"], "row": row,
            "host": os.uname().nodename, "pid": os.getpid()}
