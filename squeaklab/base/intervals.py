"""Runs of a boolean mask: the one place stick/slip, edge loading and the verdict find them."""
from __future__ import annotations

import numpy as np


def runs(mask) -> list[tuple[int, int, bool]]:
    """(first, last + 1, value) of each run of equal values."""
    m = np.asarray(mask, dtype=bool)
    if m.size == 0:
        return []
    edges = np.flatnonzero(np.diff(m.astype(np.int8))) + 1
    starts = np.r_[0, edges]
    ends = np.r_[edges, m.size]
    return [(int(s), int(e), bool(m[s])) for s, e in zip(starts, ends)]


def intervals_where(time_s, mask) -> list[tuple[float, float]]:
    """(time of the first sample, time of the last sample) of each run where ``mask`` holds."""
    t = np.asarray(time_s)
    return [(float(t[s]), float(t[e - 1])) for s, e, value in runs(mask) if value]


def overlap_s(first, second) -> float:
    """Total time, s, that two lists of (start, end) intervals share."""
    total = 0.0
    for a0, a1 in first:
        for b0, b1 in second:
            total += max(0.0, min(a1, b1) - max(a0, b0))
    return total
