"""``squeaklab sweep``: run the cases of a spec on an executor, resumably, and tabulate them.

One loop serves every executor: a window of cases is in flight (twice the workers), and
each case's row is written to ``cases/`` the moment it returns, before the next is
submitted. Cases are submitted longest first (estimated from the simulated time, the
sample rate and the static friction, which sets how stiff the stick phases are) so that the
last minutes are not spent waiting on one long case.

``critical``: per design (each combination of the swept keys), the friction at which the
design starts to squeak, by bisection on the coefficient of its friction law
(``friction.static`` with ``friction.dynamic`` at the base config's ratio to it for Stribeck,
``friction.dynamic`` for Coulomb; the ``friction_key`` column names it); ``summary.csv``
then has one row per design. By the
``linear`` method (the default) the bisection runs on the stability map (the onset of
self-excitation, with the instant of the gait and the frequency where it starts; a fraction
of a second per design). By the ``time`` method each trial is a full simulation judged by the
squeak verdict (an ordinary case, cached in ``cases/``, evaluated round by round for all
designs at once, listed in ``critical_probes.csv``), and the linear onset is given beside it.
Both assume a design that squeaks at some friction squeaks at every higher one.
"""
from __future__ import annotations

import concurrent.futures
import math
from dataclasses import dataclass, field
from pathlib import Path

from ..base.errors import ParameterError, SqueaklabError
from ..base.search import FOUND, Bisection
from ..inputs.parameters import ONSET_STATUS, dynamic_to_static_ratio, friction_search_key, friction_values
from .executors import open_executor
from .spec import Case, SweepSpec
from .store import SweepStore
from .worker import run_case, running_fraction

DEFAULT_FRICTION_SEARCH = (0.02, 0.6)
DEFAULT_FRICTION_TOLERANCE = 0.01
METHODS = ("linear", "time")
HEARTBEAT_S = 2.0          # progress is reported at least this often while cases run
# summary.csv of a critical-friction sweep: one row per design, after the swept keys
CRITICAL_COLUMNS = ("method", "friction_key", "critical_friction", "status", "bracket_low", "bracket_high", "tolerance",
                    "search_low", "search_high", "dynamic_ratio", "evaluations", "onset_time_s", "onset_frequency_Hz",
                    "onset_mechanism", "f0_dominant_at_onset_Hz", "linear_critical_friction", "linear_status")


@dataclass
class CriticalSearch:
    low: float = DEFAULT_FRICTION_SEARCH[0]
    high: float = DEFAULT_FRICTION_SEARCH[1]
    tolerance: float = DEFAULT_FRICTION_TOLERANCE
    method: str = "linear"

    def check(self) -> CriticalSearch:
        if self.method not in METHODS:
            raise ParameterError("critical_method", self.method, f"must be one of {', '.join(METHODS)}")
        if not 0 <= self.low < self.high <= 2.0:
            raise ParameterError("friction_range", f"{self.low:g}:{self.high:g}",
                                 "must satisfy 0 <= LOW < HIGH <= 2")
        if not 0 < self.tolerance < self.high - self.low:
            raise ParameterError("tolerance", self.tolerance, f"must be in (0, {self.high - self.low:g})")
        return self

    def as_dict(self) -> dict:
        return {"low": self.low, "high": self.high, "tolerance": self.tolerance, "method": self.method}

    @classmethod
    def parse(cls, friction_range: str, tolerance: float = DEFAULT_FRICTION_TOLERANCE,
              method: str = "linear") -> CriticalSearch:
        """From a ``"LOW:HIGH"`` text (the command line's ``--friction-range``)."""
        low, _, high = str(friction_range).partition(":")
        try:
            search = cls(float(low), float(high), tolerance, method)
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
    critical: list[dict] = field(default_factory=list)     # one row per design (a critical search)
    probes: list[dict] = field(default_factory=list)       # the time method's trial cases
    keys: list[str] = field(default_factory=list)          # the swept keys
    figures: list[Path] = field(default_factory=list)      # what write_figures wrote

    def lines(self) -> list[str]:
        """What the sweep did, in lines for a terminal: the cases, each design's critical friction
        (a critical search), and what was written."""
        lines = []
        if self.cases:
            failed = sum(1 for r in (self.probes or self.rows) if r.get("error"))
            lines.append(f"{len(self.cases)} cases: {self.computed} computed, {self.reused} already done"
                         + (f", {failed} failed (see the error column)" if failed else "")
                         + f"; {self.run_info['executor']} with {self.run_info['workers']} worker(s)")
        lines += [f"  {critical_line(row, self.keys)}" for row in self.critical]
        drawn = ", ".join(f"figures/{Path(p).name}" for p in self.figures)
        lines.append(f"wrote {self.folder}/ (summary.csv, sweep.json, cases/"
                     + (", critical_probes.csv" if self.probes else "") + (f", {drawn}" if drawn else "") + ")")
        return lines


def critical_line(row: dict, keys: list[str]) -> str:
    """One design's critical friction: the value (or why none), the method, and where, at what
    frequency and by which mechanism the gait first self-excites."""
    design = ", ".join(f"{k} = {row[k]}" for k in keys) or "base design"

    def onset(value, status):
        return f"{value:.3g}" if value is not None else status

    text = (f"{design}: critical {row.get('friction_key', 'friction.static')} "
            f"{onset(row['critical_friction'], row['status'])} ({row['method']})")
    if row["critical_friction"] is None and "lowest" in str(row["status"]):
        text += (" — the Stribeck law's falling slope feeds the vibration at any friction (more support damping "
                 "gives it an onset: stability --calibrate-damping)" if row.get("friction_key") == "friction.static"
                 else " — it self-excites already at the lowest friction searched")
    if row["method"] == "time":
        text += f"; linear {onset(row['linear_critical_friction'], row['linear_status'])}"
    if row.get("onset_time_s") is not None:
        frequency = row.get("onset_frequency_Hz")
        text += f"; first self-excited at t = {row['onset_time_s']:.3f} s" + (
            f", {frequency:.0f} Hz" if frequency is not None else " (non-oscillatory)")
        if row.get("onset_mechanism"):
            text += f", {row['onset_mechanism']}"
    return text


def _cost(case: Case) -> float:
    cfg = case.config
    seconds = cfg.gait.cycles * cfg.gait.period_s
    friction = max(cfg.friction.static, cfg.friction.dynamic) if cfg.friction.law != "none" else 0.0
    return seconds * (cfg.solver.sample_rate_Hz / 2e5 + 10.0 * friction)


def _job(case: Case, store: SweepStore, keep_runs: bool) -> dict:
    return {"index": case.index, "config": case.config, "config_hash": case.config_hash,
            "run_path": str(store.run_path(case)) if keep_runs else None,
            "progress_path": str(store.progress_path(case))}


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

    reported: dict[str, float] = {}

    def running(flight) -> list[float]:
        """The simulated fractions the running cases last reported. A case's never falls: its worker
        removes its progress file as it finishes, before the case is counted here as done."""
        for case in flight.values():
            fraction = running_fraction(store.progress_path(case))
            if fraction is not None:
                reported[case.config_hash] = max(fraction, reported.get(case.config_hash, 0.0))
        return [reported[c.config_hash] for c in flight.values() if c.config_hash in reported]

    for _ in range(window):
        submit_next()
    computed = 0
    while in_flight:
        finished, _ = concurrent.futures.wait(in_flight, timeout=HEARTBEAT_S,
                                              return_when=concurrent.futures.FIRST_COMPLETED)
        if not finished and progress is not None:      # long cases: say how far they are
            # a case runs once its worker has reported on it; the rest of the window waits for a worker
            known = running(in_flight)
            waiting = len(in_flight) - len(known)
            progress(total_done + computed + sum(known), total, f"{len(known)} case(s) running" + (
                f", {100 * sum(known) / len(known):.0f} % simulated on average" if known else "")
                + (f", {waiting} waiting for a worker" if waiting else ""))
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
                progress(total_done + computed + sum(running(in_flight)), total, f"case {case.index}")
            submit_next()
    return computed


def _linear_onset(design: Case, search: CriticalSearch) -> dict:
    """The stability map's onset of self-excitation for one design."""
    from ..linear.stability import critical_friction

    # film=False: a sweep's row holds the onset level, not the lubricated law's film searches (40 more maps)
    found = critical_friction(design.config, search=(search.low, search.high), tolerance=search.tolerance,
                              film=False)
    return {"friction_key": found.key, "critical_friction": found.value, "status": found.status,
            "dynamic_ratio": found.dynamic_ratio,
            "bracket_low": None if found.value is None else max(search.low, found.value - search.tolerance),
            "bracket_high": found.value, "onset_time_s": found.at_time_s, "onset_frequency_Hz": found.frequency_Hz,
            "onset_mechanism": found.mechanism}


def _linear_search(spec: SweepSpec, search: CriticalSearch, progress) -> list[dict]:
    designs = spec.cases()
    rows = []
    for i, design in enumerate(designs):
        onset = _linear_onset(design, search)
        rows.append({**design.settings, "method": "linear", **onset, "tolerance": search.tolerance,
                     "search_low": search.low, "search_high": search.high,
                     "linear_critical_friction": onset["critical_friction"], "linear_status": onset["status"]})
        if progress is not None:
            progress(i + 1, len(designs), f"design {design.index}")
    return rows


def _critical_search(executor, spec: SweepSpec, store: SweepStore, search: CriticalSearch, window: int,
                     keep_runs: bool, progress) -> tuple[list[Case], list[dict]]:
    """The time-domain onset of every design: one ``Bisection`` each, advanced a round at a time
    (every design's next probes are simulated side by side), each probe an ordinary case."""
    ratio = dynamic_to_static_ratio(spec.base)
    designs = spec.cases()
    searches = [Bisection(search.low, search.high, search.tolerance) for _ in designs]
    trials: list[dict] = [{} for _ in designs]           # per design: friction -> its case's row
    errors: list[str | None] = [None] * len(designs)
    total = (2 + math.ceil(math.log2((search.high - search.low) / search.tolerance))) * len(designs)
    all_cases: list[Case] = []
    while any(not s.done and errors[i] is None for i, s in enumerate(searches)):
        wanted = [(i, f, _trial_case(spec, designs[i], f, ratio)) for i, s in enumerate(searches)
                  if errors[i] is None for f in s.wanted()]
        cases = [c for _, _, c in wanted]
        all_cases += cases
        run_cases(executor, cases, store, window, keep_runs, progress, (len(all_cases) - len(cases), total))
        done = store.finished()
        for i, friction, case in wanted:
            row = trials[i][friction] = done[case.config_hash]["row"]
            if row.get("error") and errors[i] is None:
                errors[i] = f"error at {friction_search_key(spec.base)} = {friction:g}: {row['error']}"
            elif errors[i] is None:
                searches[i].tell(friction, row["squeaks"])
    return all_cases, [_time_onset_row(spec, d, s, t, e, search, ratio)
                       for d, s, t, e in zip(designs, searches, trials, errors)]


def _trial_case(spec: SweepSpec, design: Case, friction: float, ratio: float) -> Case:
    """The case of ``design`` with the searched friction at ``friction``."""
    values = friction_values(design.config, friction, ratio)
    return spec.case(design.index, {**design.settings, **{k: round(v, 12) for k, v in values.items()}})


def _time_onset_row(spec, design: Case, onset: Bisection, trials: dict, error: str | None, search: CriticalSearch,
                    ratio: float) -> dict:
    """summary.csv's row of one design of a time-domain search (the linear onset beside it)."""
    key = friction_search_key(spec.base)
    found = error is None and onset.status == FOUND
    linear = _linear_onset(design, search)
    return {**design.settings, "method": "time", "friction_key": key,
            "critical_friction": onset.value if found else None,
            "status": error or ONSET_STATUS[onset.status], "bracket_low": onset.low if found else None,
            "bracket_high": onset.high if found else None, "tolerance": search.tolerance,
            "search_low": search.low, "search_high": search.high,
            "dynamic_ratio": ratio if key == "friction.static" else None, "evaluations": len(trials),
            "onset_time_s": linear["onset_time_s"], "onset_frequency_Hz": linear["onset_frequency_Hz"],
            "onset_mechanism": linear["onset_mechanism"],
            "f0_dominant_at_onset_Hz": trials.get(onset.high, {}).get("f0_dominant_Hz") if found else None,
            "linear_critical_friction": linear["critical_friction"], "linear_status": linear["status"]}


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
        Per design, bisect the friction law's coefficient (``friction.static`` for Stribeck,
        ``friction.dynamic`` for Coulomb) for the squeak onset.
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
        key = friction_search_key(spec.base)
        if "friction.static" in spec.keys or "friction.dynamic" in spec.keys or "friction.law" in spec.keys:
            raise ParameterError("critical_friction", True, f"searches {key} itself; do not also sweep "
                                 "friction.static, friction.dynamic or friction.law")
    store = SweepStore(out, spec, critical.as_dict() if critical else None)
    with open_executor(executor, workers, scheduler) as (pool, run_info):
        store.open()
        before = store.finished()
        window = 2 * run_info["workers"]
        critical_rows: list[dict] = []
        cases: list[Case] = []
        if critical is None:
            cases = spec.cases()
            store.write_manifest(run_info, cases)
            counted = (sum(c.config_hash in before for c in cases), len(cases))
            computed = run_cases(pool, cases, store, window, keep_runs, progress, counted)
        elif critical.method == "linear":
            store.write_manifest(run_info, [])
            critical_rows, computed = _linear_search(spec, critical, progress), 0
        else:
            store.write_manifest(run_info, [])
            cases, critical_rows = _critical_search(pool, spec, store, critical, window, keep_runs, progress)
            computed = sum(c.config_hash not in before for c in cases)
            store.write_manifest(run_info, cases)
    if critical is None:
        store.write_summary(cases, spec.keys)
        rows = store.summary_rows(cases)
        probes = []
    else:                               # one row per design; the time method's trials apart
        store.write_table("summary.csv", ["case", *spec.keys, *CRITICAL_COLUMNS],
                          [{"case": i, **row} for i, row in enumerate(critical_rows)])
        rows = critical_rows
        probes = store.summary_rows(cases)
        if critical.method == "time":
            store.write_summary(cases, spec.keys + ["friction.static", "friction.dynamic"], "critical_probes.csv")
    drawn = write_figures(store.folder, spec, rows, critical_rows)
    return SweepOutcome(store.folder, cases, rows, computed, len(cases) - computed, run_info, critical_rows,
                        probes, list(spec.keys), drawn)
