"""A progress line on stderr over simulated time, shown only once a run takes a while."""
from __future__ import annotations

import sys
import time

SHOW_AFTER_S = 1.5


class ProgressLine:
    def __init__(self, label: str, stream=sys.stderr):
        self.label = label
        self.stream = stream
        self.start = time.perf_counter()
        self.shown = False
        self.last_decile = -1
        self.tty = stream.isatty()

    def __call__(self, done_s: float, total_s: float, steps: int) -> None:
        elapsed = time.perf_counter() - self.start
        if elapsed < SHOW_AFTER_S and done_s < total_s:
            return
        if not self.shown and done_s >= total_s:
            return  # finished before it was worth showing
        self.shown = True
        fraction = done_s / total_s if total_s > 0 else 1.0
        if self.tty:
            bar = "#" * int(30 * fraction)
            self.stream.write(f"\r{self.label} [{bar:<30}] {100 * fraction:5.1f} % "
                              f"t = {done_s:.3f}/{total_s:.3f} s, {steps:,} steps, "
                              f"{elapsed:.1f} s")
            if done_s >= total_s:
                self.stream.write("\n")
        else:
            decile = int(10 * fraction)
            if decile > self.last_decile:
                self.last_decile = decile
                self.stream.write(f"{self.label}: {100 * fraction:.0f} % (t = {done_s:.3f} s, "
                                  f"{steps:,} steps, {elapsed:.1f} s)\n")
        self.stream.flush()
