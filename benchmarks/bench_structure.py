"""Speed of a structure behind the head. Prints its figures; asserts nothing.

    python benchmarks/bench_structure.py

1. the default cycle with the compliant two-body stem and with the default beam stem reduced to
   10 coordinates (head + 7 fixed-interface modes, ``stem.mode_cutoff_Hz = 24000``), side by side
   for each method (target: the structure <= 2x the compliant time, per method);
2. the 500-point stability map with that structure (target <= 0.5 s) and with the compliant stem.

Each figure is the best of a few runs in this process, after a short run that loads the compiled
kernels, so the figures are integration (or map) time, not compile time.
"""
import time

import squeaklab
from squeaklab.inputs.setup import prepare

COMPLIANT = ["stem.model=compliant"]
STRUCTURE = ["stem.model=beam", "stem.mode_cutoff_Hz=24000"]
METHODS = ("rkf45", "rosenbrock", "auto")


def best_run(overrides: list[str], repeats: int = 2):
    squeaklab.simulate(overrides=overrides, duration_s=0.002)            # load the compiled core
    runs = [squeaklab.simulate(overrides=overrides) for _ in range(repeats)]
    return min(runs, key=lambda run: run.metadata["wall_time_s"])


def best_map_s(overrides: list[str], repeats: int = 5) -> float:
    squeaklab.stability(points=10, overrides=overrides)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        squeaklab.stability(points=500, overrides=overrides)
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    reduction = prepare(overrides=STRUCTURE).reduction
    print(f"structure: default beam stem, {reduction.model.mass_kg.shape[0]} DOF reduced to "
          f"{3 + reduction.modes} coordinates (head + {reduction.modes} modes up to "
          f"{max(reduction.mode_frequencies_Hz):.0f} Hz)")
    print(f"{'method':11s} {'compliant':>22s} {'structure':>22s} {'ratio':>7s}")
    for method in METHODS:
        figures = []
        for overrides in (COMPLIANT, STRUCTURE):
            md = best_run(overrides + [f"solver.method={method}"]).metadata
            figures.append((md["wall_time_s"], md["accepted_steps"]))
        (compliant_s, compliant_steps), (structure_s, structure_steps) = figures
        print(f"{method:11s} {compliant_s:7.2f} s {compliant_steps:>9,} steps "
              f"{structure_s:7.2f} s {structure_steps:>9,} steps {structure_s / compliant_s:6.2f}x (target <= 2x)")
    for label, overrides in (("compliant stem", COMPLIANT), ("10-coordinate structure", STRUCTURE)):
        print(f"500-point stability map, {label}: {1e3 * best_map_s(overrides):.0f} ms (target <= 500 ms)")


if __name__ == "__main__":
    main()
