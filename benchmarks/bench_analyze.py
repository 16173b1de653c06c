"""Time and peak memory of ``squeaklab analyze`` on the default run, 1 and 3 cycles, to its answer
line and to its end, against the whole ``squeaklab simulate`` process. Prints.

    python benchmarks/bench_analyze.py

Each report is made by a fresh ``squeaklab analyze`` process (as a user would run it), after
one that fills the compile and page caches; then, in this process, the analysis and each
figure of the 1-cycle report drawn one after the other (the report draws them on 2 workers);
peak RSS is the largest of the process and its figure renderers (forked; they share the
parent's pages, so the total in use is less than their sum). Targets: 1 cycle in <= 3 s
and <= 400 MB; memory growing by <= 150 MB per simulated second.
"""
from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time


def analyze(run_path: str, out: str) -> tuple[float, float, float, float]:
    """(seconds to the answer line, seconds to the end, peak RSS own and of the renderers, MiB)."""
    code = ("import resource, sys; from squeaklab.cli.main import main; code = main(sys.argv[1:]); "
            "print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, "
            "resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); sys.exit(code)")
    start = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-u", "-c", code, "analyze", run_path, "--out", out, "-q"],
                            stdout=subprocess.PIPE, text=True)
    answer_s, lines = None, []
    for line in proc.stdout:
        if answer_s is None and "(drawing the figures)" in line:
            answer_s = time.perf_counter() - start
        lines.append(line)
    if proc.wait() != 0:
        raise RuntimeError("".join(lines))
    wall = time.perf_counter() - start
    own, children = (int(v) / 1024 for v in lines[-1].split())
    return answer_s, wall, own, children


def simulate_process_s(out: str) -> float:
    """The whole ``squeaklab simulate`` process of the default run, as a user runs it."""
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "squeaklab.cli", "simulate", "--out", out, "--overwrite", "-q"],
                   capture_output=True, check=True)
    return time.perf_counter() - start


def main() -> None:
    import squeaklab

    with tempfile.TemporaryDirectory() as folder:
        simulate_process_s(os.path.join(folder, "warm.npz"))                 # compile cache
        simulate_s = min(simulate_process_s(os.path.join(folder, "sim.npz")) for _ in range(3))
        print(f"squeaklab simulate, default run, whole process: {simulate_s:.2f} s (best of 3)")
        results = {}
        for cycles in (1, 3):
            path = os.path.join(folder, f"run{cycles}.npz")
            squeaklab.simulate({"gait": {"cycles": cycles}}).save(path)
            analyze(path, os.path.join(folder, f"warm{cycles}"))        # compile cache, page cache
            best = min((analyze(path, os.path.join(folder, f"r{cycles}-{i}")) for i in range(3)),
                       key=lambda r: r[1])
            results[cycles] = best
            answer_s, wall, own, children = best
            print(f"{cycles} cycle(s): the answer line after {answer_s:.2f} s, the whole report {wall:.2f} s "
                  f"(best of 3, fresh process), peak RSS {own:.0f} MiB (renderers {children:.0f} MiB)")
        print(f"the answer line against simulate's whole process: {results[1][0] / simulate_s:.2f}x (target <= 1.5)")
        growth = (max(results[3][2:]) - max(results[1][2:])) / 2.0
        print(f"memory growth: {growth:.0f} MiB per simulated second (target <= 150)")
        print("targets: 1 cycle in <= 3 s and <= 400 MB")
        figure_times(os.path.join(folder, "run1.npz"))


def figure_times(run_path: str) -> None:
    from pathlib import Path

    from squeaklab.analysis.run_analysis import analyze_run
    from squeaklab.report.run_figures import RUN_FIGURES
    from squeaklab.report.style import write_png
    from squeaklab.simulation.result import load_result

    run = load_result(run_path)
    analyze_run(run)                                   # lazy imports and kernels loaded
    start = time.perf_counter()
    analysis = analyze_run(run)
    print(f"analyze_run (warm, in process): {time.perf_counter() - start:.2f} s")
    figures = [f for f in RUN_FIGURES if f.applies(analysis)]
    with tempfile.TemporaryDirectory() as folder:
        write_png(lambda: figures[0].draw(analysis), Path(folder) / "warm.png")   # fonts, caches
        times = {}
        for figure in figures:
            start = time.perf_counter()
            write_png(lambda figure=figure: figure.draw(analysis), Path(folder) / f"{figure.key}.png")
            times[figure.key] = time.perf_counter() - start
    print("figures, one after the other: " + ", ".join(f"{key} {t:.2f} s" for key, t in times.items())
          + f"; total {sum(times.values()):.2f} s")


if __name__ == "__main__":
    main()
