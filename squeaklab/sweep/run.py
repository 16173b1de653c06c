"""``squeaklab sweep``: run the cases of a spec on an executor, resumably, and tabulate them.

One loop serves every executor: a window of cases is in flight (twice the workers), and
each case's row is written to ``cases/`` the moment it returns, before the next is
submitted. Cases are submitted longest first (estimated from the simulated time, the
sample rate and the static friction, which sets how stiff the stick phases are) so that the
last minutes are not spent waiting on one long case.

``critical_friction``: per design (each combination of the swept keys), the static friction
at which the design starts to squeak, by bisection on ``friction.static`` with
``friction.dynamic`` at the base config's ratio to it. It assumes a design that squeaks at
some friction squeaks at every higher one; each trial is an ordinary case (cached in
``cases/``), evaluated round by round for all designs at once.
"""
from __future__ import annotations

import concurrent.futures
import math
from dataclasses import dataclass, field
from pathlib import Path

from ..base.errors import ParameterError, SqueaklabError
from ..inputs.parameters import dynamic_to_static_ratio
from .executors import open_executor
from .spec import Case, SweepSpec
from .store import SweepStore
from .worker import run_case

DEFAULT_FRICTION_SEARCH = (0.02, 0.6)
DEFAULT_FRICTION_TOLERANCE = 0.01


@dataclass
class CriticalSearch:
    low: float = DEFAULT_FRICTION_SEARCH[0]
    high: float = DEFAULT_FRICTION_SEARCH[1]
    tolerance: float = DEFAULT_FRICTION_TOLERANCE

    def check(self) -> "CriticalSearch":
        if not 0 <= self.low < self.high <= 2.0:
            raise ParameterError("friction_range", f"{self.low:g}:{self.high:g}",
                                 "must satisfy 0 <= LOW < HIGH <= 2")
        if not 0 < self.tolerance < self.high - self.low:
            raise ParameterError("tolerance", self.tolerance, f"must be in (0, {self.high - self.low:g})")
        return self

    def as_dict(self) -> dict:
        return {"low": self.low, "high": self.high, "tolerance": self.tolerance}

    @classmethod
    def parse(cls, friction_range: str, tolerance: float = DEFAULT_FRICTION_TOLERANCE) -> "CriticalSearch":
        """From a ``"LOW:HIGH"`` text (the command line's ``--friction-range``)."""
        low, _, high = str(friction_range).partition(":")
        try:
            search = cls(float(low), float(high), tolerance)
        except ValueError:
            raise ParameterError("friction_range", friction_range, "must look like LOW:HIGH") from None
        return search.check()


@dataclass
class SweepOutcome:
    folder: Path
    cases: list[Case]
    rows: list[dict]
    computed: int
    reused: int
    run_info: dict
    critical: list[dict] = field(default_factory=list)


def _cost(case: Case) -> float:
    cfg = case.config
    seconds = cfg.gait.cycles * cfg.gait.period_s
    friction = max(cfg.friction.static, cfg.friction.dynamic) if cfg.friction.law != "none" else 0.0
    return seconds * (cfg.solver.sample_rate_Hz / 2e5 + 10.0 * friction)


def _job(case: Case, store: SweepStore, keep_runs: bool) -> dict:
    return {"index": case.index, "config": case.config, "config_hash": case.config_hash,
            "run_path": str(store.run_path(case)) if keep_runs else None}


def run_cases(executor, cases: list[Case], store: SweepStore, window: int, keep_runs: bool = False,
              progress=None, counted: tuple[int, int] = (0, 0)) -> int:
    """Run the ``cases`` not yet in ``store``; returns how many were computed."""
    done = store.finished()
    pending = sorted((c for c in cases if c.config_hash not in done), key=_cost, reverse=True)
    total_done, total = counted
    queue = iter(pending)
    in_flight: dict = {}

    def submit_next():
        case = next(queue, None)
        if case is not None:
            in_flight[executor.submit(run_case, _job(case, store, keep_runs))] = case

    for _ in range(window):
        submit_next()
    computed = 0
    while in_flight:
        finished, _ = concurrent.futures.wait(in_flight, return_when=concurrent.futures.FIRST_COMPLETED)
        for future in finished:
            case = in_flight.pop(future)
            try:
                result = future.result()
            except concurrent.futures.process.BrokenProcessPool:
                raise SqueaklabError(f"a worker process died while running case {case.index}; the finished "
                                     "cases are kept: run the same command again to resume") from None
            store.write_case(case, result)
            computed += 1
            if progress is not None:
                progress(total_done + computed, total, f"case {case.index}")
            submit_next()
    return computed


def _critical_search(executor, spec: SweepSpec, store: SweepStore, search: CriticalSearch, window: int,
                     keep_runs: bool, progress) -> tuple[list[Case], list[dict]]:
    ratio = dynamic_to_static_ratio(spec.base)
    designs = spec.cases()
    state = [{"design": d, "low": search.low, "high": search.high, "status": None, "trials": {},
              "next": [search.low, search.high]} for d in designs]
    per_design = 2 + math.ceil(math.log2((search.high - search.low) / search.tolerance))
    total = per_design * len(designs)

    def trial(design: Case, friction: float) -> Case:
        settings = {**design.settings, "friction.static": round(friction, 12),
                    "friction.dynamic": round(ratio * friction, 12)}
        return spec.case(design.index, settings)

    all_cases: list[Case] = []
    while any(st["next"] for st in state):
        wanted = [(st, f, trial(st["design"], f)) for st in state for f in st["next"]]
        cases = [c for _, _, c in wanted]
        all_cases += cases
        run_cases(executor, cases, store, window, keep_runs, progress, (len(all_cases) - len(cases), total))
        done = store.finished()
        for st, f, c in wanted:
            st["trials"][f] = done[c.config_hash]["row"]
        for st in state:
            evaluated, st["next"] = st["next"], []
            if not evaluated:
                continue
            errors = [f for f in evaluated if st["trials"][f].get("error")]
            if errors:
                st["status"] = f"error at friction.static = {errors[0]:g}: {st['trials'][errors[0]]['error']}"
                continue
            if len(evaluated) == 2:                 # the bracket's ends
                if st["trials"][search.low]["squeaks"]:
                    st["status"] = "squeaks at the lowest friction searched"
                elif not st["trials"][search.high]["squeaks"]:
                    st["status"] = "silent up to the highest friction searched"
            else:
                middle = evaluated[0]
                if st["trials"][middle]["squeaks"]:
                    st["high"] = middle
                else:
                    st["low"] = middle
            if st["status"] is None:
                if st["high"] - st["low"] > search.tolerance:
                    st["next"] = [0.5 * (st["low"] + st["high"])]
                else:
                    st["status"] = "found"
    rows = []
    for st in state:
        found = st["status"] == "found"
        onset = st["trials"].get(st["high"], {}) if found else {}
        rows.append({**st["design"].settings,
                     "critical_friction": st["high"] if found else None,
                     "status": st["status"], "bracket_low": st["low"] if found else None,
                     "bracket_high": st["high"] if found else None, "tolerance": search.tolerance,
                     "dynamic_ratio": ratio, "evaluations": len(st["trials"]),
                     "f0_dominant_at_onset_Hz": onset.get("f0_dominant_Hz")})
    return all_cases, rows


def run_sweep(spec: SweepSpec, out, *, executor: str = "process", workers: int | None = None,
              scheduler: str | None = None, keep_runs: bool = False,
              critical: CriticalSearch | None = None, progress=None) -> SweepOutcome:
    """Run (or resume) the sweep into the folder ``out`` and write its tables and figures.

    Parameters
    ----------
    spec : SweepSpec
        From ``build_spec`` (base config, ``--param`` axes or a TOML spec).
    out : path
        The sweep folder; an existing folder of the same sweep is resumed.
    executor : {"process", "serial", "dask"}
        Where the cases run (``process``: one worker per core).
    workers : int, optional
        Worker processes (process) or local dask workers.
    scheduler : str, optional
        A dask scheduler address (default ``DASK_SCHEDULER_ADDRESS`` or a local cluster).
    keep_runs : bool
        Also keep every case's result file in ``out/runs/``.
    critical : CriticalSearch, optional
        Per design, bisect ``friction.static`` for the time-domain squeak onset.
    progress : callable(done, total, label), optional

    Returns
    -------
    SweepOutcome
        ``rows`` (one dict per case, the columns of summary.csv), ``critical`` (one dict per
        design when searched), ``cases``, ``computed``/``reused`` counts, ``folder``.
        In a script, call it under ``if __name__ == "__main__":`` (workers are spawned).
    """
    from .plots import write_figures

    if critical is not None:
        critical.check()
        if "friction.static" in spec.keys or "friction.dynamic" in spec.keys:
            raise ParameterError("critical_friction", True, "searches friction.static itself; do not also "
                                 "sweep friction.static or friction.dynamic")
        if spec.base.friction.law != "stribeck":
            raise SqueaklabError(f"friction.law = {spec.base['friction']['law']!r}: the critical friction is "
                                 "searched on the stribeck law")
    store = SweepStore(out, spec, critical.as_dict() if critical else None)
    with open_executor(executor, workers, scheduler) as (pool, run_info):
        store.open()
        before = store.finished()
        window = 2 * run_info["workers"]
        critical_rows: list[dict] = []
        if critical is None:
            cases = spec.cases()
            store.write_manifest(run_info, cases)
            counted = (sum(c.config_hash in before for c in cases), len(cases))
            computed = run_cases(pool, cases, store, window, keep_runs, progress, counted)
        else:
            store.write_manifest(run_info, [])
            cases, critical_rows = _critical_search(pool, spec, store, critical, window, keep_runs, progress)
            computed = sum(c.config_hash not in before for c in cases)
            store.write_manifest(run_info, cases)
    keys = spec.keys + (["friction.static", "friction.dynamic"] if critical else [])
    store.write_summary(cases, keys)
    if critical is not None:
        store.write_table("critical_friction.csv",
                          [*spec.keys, "critical_friction", "status", "bracket_low", "bracket_high",
                           "tolerance", "dynamic_ratio", "evaluations", "f0_dominant_at_onset_Hz"],
                          critical_rows)
    rows = store.summary_rows(cases)
    write_figures(store.folder, spec, rows, critical_rows)
    return SweepOutcome(store.folder, cases, rows, computed, len(cases) - computed, run_info, critical_rows)
