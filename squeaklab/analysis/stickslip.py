"""Stick, slip and stick-slip phases over the gait (seed Fig. 9)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .runs import runs

STICK, SLIP, STICK_SLIP = "stick", "slip", "stick-slip"


@dataclass
class Phase:
    label: str
    start_s: float
    end_s: float

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s


def segment_stick_slip(time_s, sliding_speed_m_s, v0_m_s: float,
                       min_phase_s: float = 0.002) -> list[Phase]:
    """Label the gait as stick (|v_t| < v0), slip, and stick-slip.

    A sample sticks when its sliding speed is below ``v0_m_s`` (the friction law's
    velocity tolerance). Stick or slip runs shorter than ``min_phase_s`` (default 2 ms,
    i.e. alternation faster than 250 Hz) are not phases of their own: consecutive short
    runs merge into one stick-slip interval, and a short run between two long runs of the
    other kind joins them.
    """
    t = np.asarray(time_s, dtype=float)
    stick = np.asarray(sliding_speed_m_s, dtype=float) < v0_m_s
    dt = np.median(np.diff(t)) if t.size > 1 else 0.0
    phases: list[Phase] = []
    pending_short: list[tuple[int, int, bool]] = []

    def flush():
        if not pending_short:
            return
        s, e = pending_short[0][0], pending_short[-1][1]
        if len(pending_short) == 1:        # a lone blip: absorb it into the phase before
            if phases:
                phases[-1].end_s = t[e - 1] + dt
            else:
                phases.append(Phase(STICK if pending_short[0][2] else SLIP, t[s], t[e - 1] + dt))
        else:
            phases.append(Phase(STICK_SLIP, t[s], t[e - 1] + dt))
        pending_short.clear()

    for s, e, is_stick in runs(stick):
        if (e - s) * dt < min_phase_s:
            pending_short.append((s, e, is_stick))
            continue
        flush()
        label = STICK if is_stick else SLIP
        if phases and phases[-1].label == label:
            phases[-1].end_s = t[e - 1] + dt
        else:
            phases.append(Phase(label, t[s], t[e - 1] + dt))
    flush()
    return phases


def phase_fractions(phases: list[Phase]) -> dict[str, float]:
    """Fraction of the analysed time spent in each kind of phase."""
    total = sum(p.duration_s for p in phases) or 1.0
    return {label: sum(p.duration_s for p in phases if p.label == label) / total
            for label in (STICK, SLIP, STICK_SLIP)}
