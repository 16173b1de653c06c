"""Speed of a sweep: 16 cases run serially and on 2 worker processes. Prints; asserts nothing.

    python benchmarks/bench_sweep.py [--cases 16] [--period 0.25]

The cases are the default design at 16 static frictions from 0.10 to 0.40 (their cost
differs by about 2x, so the balance of the pool is exercised), each a gait cycle of
``--period`` seconds. Figures:

- speed-up of 2 process workers over serial (target >= 1.8x on 2 cores);
- overhead beyond the simulation (target <= 5 %): the sweep's wall time times its workers,
  less the simulations' own time, over the simulations' time; split into the per-case
  analysis (squeak summary and design numbers) and everything else (start-up, scheduling,
  case files);
- the same 16 cases on 2 workers with ``solver.method = "rosenbrock"``, and its speed-up over
  RKF45.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile

CODE = """
import json, sys, time
from squeaklab.sweep import build_spec, run_sweep
spec = build_spec(overrides=["gait.period_s={period}", "solver.method={method}"],
                  params=["friction.static=0.1:0.4:{cases}"])
start = time.perf_counter()
outcome = run_sweep(spec, sys.argv[1], executor="{executor}", workers={workers})
wall = time.perf_counter() - start
rows = outcome.rows
print(json.dumps({{"wall_s": wall, "simulation_s": sum(r["simulate_wall_s"] for r in rows),
                  "case_s": sum(r["wall_s"] for r in rows), "errors": sum(bool(r["error"]) for r in rows)}}))
"""


def measure(executor: str, workers: int, cases: int, period: float, method: str = "rkf45") -> dict:
    with tempfile.TemporaryDirectory() as folder:
        code = CODE.format(period=period, cases=cases, executor=executor, workers=workers, method=method)
        out = subprocess.run([sys.executable, "-c", code, os.path.join(folder, "sweep")], check=True,
                             capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--cases", type=int, default=16)
    parser.add_argument("--period", type=float, default=0.25)
    args = parser.parse_args()
    measure("serial", 1, 2, args.period)          # the compile cache exists before timing
    measure("serial", 1, 2, args.period, "rosenbrock")
    rows = {}
    for executor, workers in (("serial", 1), ("process", 2)):
        rows[executor] = m = measure(executor, workers, args.cases, args.period)
        analysis = (m["case_s"] - m["simulation_s"]) / m["simulation_s"]
        rest = (m["wall_s"] * workers - m["case_s"]) / m["simulation_s"]
        print(f"{executor:8s} {workers} worker(s): {args.cases} cases in {m['wall_s']:.2f} s; simulations "
              f"{m['simulation_s']:.2f} s; overhead beyond them {100 * (analysis + rest):.1f} % "
              f"(per-case analysis {100 * analysis:.1f} %, start-up/scheduling/files {100 * rest:.1f} %); "
              f"{m['errors']} failed")
    speedup = rows["serial"]["wall_s"] / rows["process"]["wall_s"]
    print(f"speed-up of 2 process workers over serial: {speedup:.2f}x (target >= 1.8x on 2 cores)")
    m = measure("process", 2, args.cases, args.period, "rosenbrock")
    print(f"rosenbrock, 2 worker(s): {args.cases} cases in {m['wall_s']:.2f} s; simulations {m['simulation_s']:.2f} s "
          f"({rows['process']['simulation_s'] / m['simulation_s']:.1f}x less than RKF45's); the sweep "
          f"{rows['process']['wall_s'] / m['wall_s']:.2f}x faster; {m['errors']} failed")


if __name__ == "__main__":
    main()
