"""The model's parameters as a slot-indexed float64 array (what the core takes) against a
``NamedTuple`` of floats (poliastro's habit), on the same runs. Prints; asserts nothing.

    python benchmarks/parameter_bundle.py [--rounds N]

Every kernel reads the parameters as ``model[L.SLOT]``; numba compiles that as a constant index
into a tuple as well as into an array, so the same compiled core runs on either (numba compiles
the loop once more for the tuple's type, ``Model`` below). Each round runs every case once with
each, in alternation, in fresh processes (as a user runs them; the integration's wall time after
a first 1 ms run has loaded the loop); prints the fastest of the rounds, the ratio, and whether
the results are identical to the bit.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import NamedTuple

from squeaklab.core.layout import N_MODEL

HERE = Path(__file__).resolve().parents[1]
CASES = {"default (auto)": [], "compliant (auto)": ["stem.model=compliant"], "beam (auto)": ["stem.model=beam"],
         "default rkf45": ["solver.method=rkf45"]}

# the model vector's slots as fields (their names do not reach the compiled code: the slots' indices do);
# defined in an importable module, so numba caches what it compiles for it
Model = NamedTuple("Model", [(f"slot_{i}", float) for i in range(N_MODEL)])


RUN = """
import json, sys
sys.path.insert(0, sys.argv[1])
sys.path.insert(0, sys.argv[1] + "/benchmarks")
import squeaklab
from parameter_bundle import Model
from squeaklab.inputs.setup import Setup, prepare

overrides, bundle = json.loads(sys.argv[2]), sys.argv[3]
if bundle == "tuple":
    array_problem = Setup.problem.fget
    Setup.problem = property(lambda self: array_problem(self)._replace(model=Model(*map(float, self.model))))
setup = prepare(None, overrides)
squeaklab.simulate(setup, duration_s=0.001)          # the first call loads (or compiles) the loop
run = squeaklab.simulate(setup)
print(json.dumps([run.metadata["wall_time_s"], run.digest()]))
"""


def one(overrides: list[str], bundle: str, cache: str) -> tuple[float, str]:
    done = subprocess.run([sys.executable, "-c", RUN, str(HERE), json.dumps(overrides), bundle],
                          capture_output=True, text=True, check=True, env=dict(os.environ, NUMBA_CACHE_DIR=cache))
    wall, digest = json.loads(done.stdout.strip().splitlines()[-1])
    return wall, digest


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    bundles = ("array", "tuple")
    # a cache of its own: an index that holds the tuple's overloads cannot be read where this
    # module is not importable (every other process)
    with tempfile.TemporaryDirectory() as cache:
        for overrides in CASES.values():           # compile each variant into the cache first
            for bundle in bundles:
                one(overrides, bundle, cache)
        found = {(case, b): [] for case in CASES for b in bundles}
        for round_index in range(args.rounds):
            for case, overrides in CASES.items():
                for bundle in bundles if round_index % 2 == 0 else reversed(bundles):
                    found[(case, bundle)].append(one(overrides, bundle, cache))
    print(f"{'case':20s} {'array':>8s} {'tuple':>8s} {'tuple/array':>11s}  results   "
          f"(integration wall time, fastest of {args.rounds} rounds of fresh processes in alternation)")
    for case in CASES:
        array, tuple_ = found[(case, "array")], found[(case, "tuple")]
        a, t = min(w for w, _ in array), min(w for w, _ in tuple_)
        same = "identical" if array[0][1] == tuple_[0][1] else "DIFFER"
        print(f"{case:20s} {a:7.3f}s {t:7.3f}s {t / a:11.3f}  {same}")


if __name__ == "__main__":
    main()
