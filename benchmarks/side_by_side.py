"""Two source trees of squeaklab timed side by side, in one process or in whole processes.
Prints; asserts nothing.

    python benchmarks/side_by_side.py --base DIR [--rounds N] [--only NAME ...] [--case NAME=K=V,K=V]
                                      [--processes]

``--processes`` runs every case of every round as a fresh process of each tree (its own warm
numba cache), as a user runs ``squeaklab simulate``: it prints the process's wall time and the
integration's (``wall_time_s``). Without it, both trees share one process (below).

``DIR`` is another checkout (``git worktree add /tmp/base <commit>``); the tree this script sits
in is the other. The base tree's package is copied to a temporary folder as ``squeaklab_base``
(squeaklab imports itself relatively), so both load into this one process; each round then runs
every case once in each tree, in alternation, so that a machine whose speed drifts slows both
alike. Prints the fastest of the rounds in each tree (the cycle is deterministic: anything
slower is the machine), their ratio, the median ratio of the rounds, and whether the two trees
took the same accepted steps.

The cases are ``bench_simulate.py``'s cycles and a beam stem, plus any ``--case``.
"""
from __future__ import annotations

import argparse
import importlib
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]

CASES = {
    "default (auto)": [],
    "compliant (auto)": ["stem.model=compliant"],
    "beam (auto)": ["stem.model=beam"],
    "default rkf45": ["solver.method=rkf45"],
    "default rosenbrock": ["solver.method=rosenbrock"],
    "0.3/0.2 rkf45": ["friction.static=0.3", "friction.dynamic=0.2", "solver.method=rkf45"],
    "0.3/0.2 rosenbrock": ["friction.static=0.3", "friction.dynamic=0.2", "solver.method=rosenbrock"],
}


def load_trees(base: Path, scratch: Path, this: Path = HERE) -> dict:
    """Both packages, imported: this tree's as ``squeaklab``, the base's as ``squeaklab_base``."""
    shutil.copytree(base / "squeaklab", scratch / "squeaklab_base",
                    ignore=shutil.ignore_patterns("__pycache__"))
    sys.path.insert(0, str(scratch))
    sys.path.insert(0, str(this))
    return {"base": importlib.import_module("squeaklab_base"), "this": importlib.import_module("squeaklab")}


# the run's CPU time as well as its wall time: on a shared virtual machine the wall time of the
# same run varies by 50 % from minute to minute, its CPU time by a few per cent
PROCESS_RUN = ("import json, resource, sys; sys.path.insert(0, sys.argv[1]); import squeaklab; "
               "cpu = resource.getrusage(resource.RUSAGE_SELF).ru_utime; "
               "run = squeaklab.simulate(overrides=json.loads(sys.argv[2])); "
               "cpu = resource.getrusage(resource.RUSAGE_SELF).ru_utime - cpu; "
               "print(json.dumps([run.metadata['wall_time_s'], cpu, run.metadata['accepted_steps']]))")


def process_run(tree: Path, overrides: list[str], cache: Path) -> tuple[float, float, float, int]:
    """(process wall s, integration wall s, simulate's CPU s, accepted steps) of one fresh process of
    ``tree``."""
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", PROCESS_RUN, str(tree), json.dumps(overrides)], env=env,
                          capture_output=True, text=True, check=True)
    whole = time.perf_counter() - start
    integration, cpu, steps = json.loads(done.stdout.strip().splitlines()[-1])
    return whole, integration, cpu, steps


def compare_processes(trees: dict[str, Path], cases: dict, rounds: int) -> None:
    """The cases in fresh processes of each tree, in alternation; the fastest of the rounds."""
    with tempfile.TemporaryDirectory() as scratch:
        caches = {name: Path(scratch) / name for name in trees}
        for name, tree in trees.items():                  # compile every variant into its tree's cache
            for overrides in cases.values():
                process_run(tree, overrides, caches[name])
        found = {(case, name): [] for case in cases for name in trees}
        for round_index in range(rounds):
            for case, overrides in cases.items():
                order = list(trees) if round_index % 2 == 0 else list(reversed(trees))
                for name in order:
                    found[(case, name)].append(process_run(trees[name], overrides, caches[name]))
    print(f"{'case':22s} {'process base':>12s} {'this':>8s} {'ratio':>6s}   {'integration base':>16s} {'this':>8s} "
          f"{'ratio':>6s}   {'simulate CPU base':>17s} {'this':>8s} {'ratio':>6s}  steps   "
          f"(fastest of {rounds} rounds of whole processes in alternation)")
    for case in cases:
        base, this = found[(case, "base")], found[(case, "this")]
        best = [(min(r[k] for r in base), min(r[k] for r in this)) for k in range(3)]
        same = "same" if base[0][3] == this[0][3] else f"{base[0][3]:,} against {this[0][3]:,}"
        columns = "   ".join(f"{b:{w}.3f}s {t:7.3f}s {t / b:6.3f}" for (b, t), w in zip(best, (11, 15, 16)))
        print(f"{case:22s} {columns}  {same}")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--base", required=True, help="the other source tree")
    parser.add_argument("--this", default=str(HERE), help="the tree to compare (default: this one)")
    parser.add_argument("--rounds", type=int, default=15)
    parser.add_argument("--only", nargs="*", default=None, help="case names to run")
    parser.add_argument("--case", action="append", default=[], help="NAME=KEY=VALUE,KEY=VALUE")
    parser.add_argument("--processes", action="store_true", help="whole processes, as a user runs them")
    args = parser.parse_args()
    cases = dict(CASES)
    for text in args.case:
        label, _, overrides = text.partition("=")
        cases[label] = [o for o in overrides.split(",") if o]
    if args.only:
        cases = {k: v for k, v in cases.items() if k in args.only}
    if args.processes:
        compare_processes({"base": Path(args.base).resolve(), "this": Path(args.this).resolve()}, cases, args.rounds)
        return
    with tempfile.TemporaryDirectory() as scratch:
        trees = load_trees(Path(args.base).resolve(), Path(scratch), Path(args.this).resolve())
        for package in trees.values():                    # compile (or load) every variant first
            for overrides in cases.values():
                package.simulate(overrides=overrides, duration_s=0.002)
        walls = {(case, name): [] for case in cases for name in trees}
        steps = {}
        for round_index in range(args.rounds):
            for case, overrides in cases.items():
                for name, package in trees.items() if round_index % 2 == 0 else reversed(trees.items()):
                    run = package.simulate(overrides=overrides)
                    walls[(case, name)].append(run.metadata["wall_time_s"])
                    steps[(case, name)] = run.metadata["accepted_steps"]
    print(f"{'case':22s} {'base':>8s} {'this':>8s} {'this/base':>9s} {'median':>7s}  steps   (fastest of "
          f"{args.rounds} rounds in alternation, one process; median: of the rounds' ratios)")
    for case in cases:
        base, this = walls[(case, "base")], walls[(case, "this")]
        ratios = statistics.median(t / b for t, b in zip(this, base))
        same = "same" if steps[(case, "base")] == steps[(case, "this")] else \
            f"{steps[(case, 'base')]:,} against {steps[(case, 'this')]:,}"
        print(f"{case:22s} {min(base):7.3f}s {min(this):7.3f}s {min(this) / min(base):9.3f} {ratios:7.3f}  {same}")


if __name__ == "__main__":
    main()
