"""Laws fitted over a sweep's designs: the squeak f0 against the head radius as a power law
f ∝ R^k per gait phase (ordinary least squares on log f against log R; the exponent's 95 %
interval from Student's t with n − 2 degrees of freedom)."""
from __future__ import annotations

import math

import numpy as np

HEAD_RADIUS = "implant.head_radius_m"
PHASE_COLUMNS = (("stance", "f0_stance_Hz"), ("swing", "f0_swing_Hz"), ("dominant", "f0_dominant_Hz"))


def as_float(value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def power_law(x, y) -> dict | None:
    """Fit y = A x^k: exponent k, its standard error and 95 % interval, and A."""
    from scipy.stats import t as student

    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    x, y = np.log(x[keep]), np.log(y[keep])
    n = x.size
    if n < 3 or np.ptp(x) == 0:
        return None
    k, a = np.polyfit(x, y, 1)
    residual = y - (a + k * x)
    se = math.sqrt(float(residual @ residual) / (n - 2) / float(np.sum((x - x.mean()) ** 2)))
    half = float(student.ppf(0.975, n - 2)) * se
    return {"exponent": float(k), "exponent_se": se, "exponent_ci95": [float(k - half), float(k + half)],
            "prefactor": float(math.exp(a)), "points": int(n)}


def group_rows(rows: list[dict], keys: list[str], x_key: str) -> dict[tuple, list[dict]]:
    others = [k for k in keys if k != x_key]
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault(tuple((k, row.get(k)) for k in others), []).append(row)
    return groups


def head_size_fits(rows: list[dict], keys: list[str]) -> list[dict]:
    """One power law per phase and per combination of the other swept keys (``group``);
    phases where fewer than three head sizes give an f0 have none."""
    fits = []
    for label, members in group_rows(rows, keys, HEAD_RADIUS).items():
        radius = np.array([as_float(r[HEAD_RADIUS]) for r in members])
        for phase, column in PHASE_COLUMNS:
            fit = power_law(radius, np.array([as_float(r.get(column)) for r in members]))
            if fit is not None:
                fits.append({"phase": phase, "column": column, "group": dict(label), **fit})
    return fits
