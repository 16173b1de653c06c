"""What runs on a worker: one case in, one row out. Top-level functions, so that a process
pool or a dask worker can import them; everything heavy is imported inside."""
from __future__ import annotations

import os
import time

RESULT_COLUMNS = ("squeaks", "f0_median_Hz", "f0_stance_Hz", "f0_swing_Hz", "f0_dominant_Hz",
                  "f0_dominant_stance_Hz", "f0_dominant_swing_Hz", "sounding_s", "sounding_stance_s",
                  "sounding_swing_s", "f0_p5_Hz", "f0_p95_Hz", "max_penetration_m", "peak_pressure_Pa",
                  "max_moment_Nm", "min_edge_margin_deg", "sliding_distance_m", "wear_J_per_cycle",
                  "accepted_steps", "simulate_wall_s", "wall_s", "error")
THREAD_VARIABLES = ("NUMBA_NUM_THREADS", "OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


def init_worker() -> None:
    """Once per worker process: one thread each (the workers are the parallelism), and the
    compile cache loaded by a 1 ms run, so no case pays for it."""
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
    from ..analysis.squeak import analyse_run_squeak
    from ..analysis.vibration import vibration_of_run
    from ..base.errors import IntegrationError, SqueaklabError
    from ..simulation.driver import simulate

    start = time.perf_counter()
    row: dict = {}
    error = ""
    try:
        run = simulate(job["config"])
        vibration = vibration_of_run(run)
        summary = analyse_run_squeak(run, vibration).summary
        row.update(summary.row())
        row.update(design_metrics(run, vibration))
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
