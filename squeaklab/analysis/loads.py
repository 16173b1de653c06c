"""Moments, contact stress, edge loading and wear over the gait (the paper's Fig. 11)."""
from __future__ import annotations


import numpy as np

from ..inputs.rim import cup_pole
from .paths import unit


def sliding_envelope(signal, fs: float, window_s: float = 0.005) -> tuple[np.ndarray, np.ndarray]:
    """Running minimum and maximum over ``window_s`` (centered): the vibration envelope.
    ``max - min`` is the oscillation range at each instant."""
    from .filters import running_min_max

    return running_min_max(signal, max(1, int(round(window_s * fs))))


def edge_margin_deg(contact_normal, contact_radius_m, cup_radius_m: float,
                    inclination_deg: float, anteversion_deg: float, coverage_deg: float,
                    position_m=None, head_radius_m: float = 0.0) -> np.ndarray:
    """Angle from the contact patch's outer edge to the liner rim, deg (N,).

    Half the coverage angle minus (angle of the contact point from the pole + patch half-angle
    a/R_c): at or below 0 the seat's Hertz patch reaches the rim and the joint is edge loading.
    The contact point is p + R_b n (``position_m``, ``head_radius_m``; without them, the direction of
    n, which is the same on the seat); on the edge it lies past the cap, so the margin is negative.
    """
    pole = cup_pole(inclination_deg, anteversion_deg)
    point = np.asarray(contact_normal, dtype=float) if position_m is None else \
        np.asarray(position_m) + head_radius_m * np.asarray(contact_normal)
    n = unit(point)
    from_pole = np.degrees(np.arccos(np.clip(n @ pole, -1.0, 1.0)))
    patch = np.degrees(np.asarray(contact_radius_m) / cup_radius_m)
    margin = 0.5 * coverage_deg - (from_pole + patch)
    return np.where(np.linalg.norm(contact_normal, axis=1) > 0, margin, np.nan)


def archard_sliding_work(time_s, normal_force_N, sliding_velocity_m_s) -> float:
    """Wear index: integral of F_n |v_t| dt over the run, J (= N m of sliding)."""
    power = np.asarray(normal_force_N) * np.linalg.norm(sliding_velocity_m_s, axis=1)
    return float(np.trapezoid(power, time_s))


def ideal_sliding_work(time_s, load_N, angular_velocity_rad_s, head_radius_m: float) -> float:
    """The same index for the ideal joint: contact along the load, |v_t| = R_b |Omega x n|."""
    n = unit(load_N)
    speed = head_radius_m * np.linalg.norm(np.cross(angular_velocity_rad_s, n), axis=1)
    return float(np.trapezoid(np.linalg.norm(load_N, axis=1) * speed, time_s))
