"""Contact point paths, sliding tracks and the head's vibration (seed Figs. 5, 6 and 8)."""
from __future__ import annotations

import numpy as np

from ..gait import femur_rotation


def unit(vectors) -> np.ndarray:
    v = np.asarray(vectors, dtype=float)
    norm = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, norm, out=np.zeros_like(v), where=norm > 0)


def contact_point_on_cup(contact_normal, cup_radius_m: float) -> np.ndarray:
    """Contact point on the cup surface, cup frame (N, 3), m: R_c n."""
    return cup_radius_m * unit(contact_normal)


def contact_point_on_head(contact_normal, gait_angles_deg, head_radius_m: float) -> np.ndarray:
    """Contact point in head (femur) coordinates (N, 3), m: R_b R(t)^T n."""
    rotation = femur_rotation(gait_angles_deg)
    return head_radius_m * np.einsum("nji,nj->ni", rotation, unit(contact_normal))


def sliding_track(gait_angles_deg, head_radius_m: float, start_index: int,
                  contact_normal) -> np.ndarray:
    """Saikko & Calonius: the head point under the contact at ``start_index`` (heel
    strike), carried with the femur, in the cup frame (N, 3), m."""
    rotation = femur_rotation(gait_angles_deg)
    point_on_head = rotation[start_index].T @ unit(contact_normal[start_index])
    return head_radius_m * rotation @ point_on_head


def ideal_contact_normal(load_N) -> np.ndarray:
    """Frictionless joint without clearance: the contact sits along the load."""
    return unit(load_N)


def path_length(points) -> np.ndarray:
    """Cumulative length along (N, 3) points, m (chords; at 200 kHz they are the arc)."""
    steps = np.linalg.norm(np.diff(np.asarray(points, dtype=float), axis=0), axis=1)
    return np.r_[0.0, np.cumsum(steps)]


def sliding_distance(time_s, sliding_velocity_m_s) -> np.ndarray:
    """Cumulative relative sliding at the contact, integral of |v_t| dt, m."""
    speed = np.linalg.norm(sliding_velocity_m_s, axis=1)
    t = np.asarray(time_s, dtype=float)
    return np.r_[0.0, np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(t))]


def first_contact_index(penetration_m) -> int:
    """Index of the first sample in contact (the heel-strike contact for a centre start)."""
    inside = np.flatnonzero(np.asarray(penetration_m) > 0)
    return int(inside[0]) if inside.size else 0


def settled_contact_index(impact_velocity_m_s, first_contact: int = 0) -> int:
    """Index of the last contact onset: from there the head stays in contact (the bounces
    of a start at the cup centre are over). ``impact_velocity_m_s`` changes at each onset."""
    changes = np.flatnonzero(np.diff(np.asarray(impact_velocity_m_s)[first_contact:])) + 1
    return first_contact + int(changes[-1]) if changes.size else first_contact


def vibration_amplitude(position_m, fs: float, cutoff_Hz: float = 150.0) -> dict:
    """Per-axis vibration of the head centre above ``cutoff_Hz``: RMS and peak-to-peak, m."""
    from .spectral import highpass

    hp = highpass(position_m, fs, cutoff_Hz, axis=0)
    return {"rms_m": np.sqrt(np.mean(hp**2, axis=0)).tolist(),
            "peak_to_peak_m": np.ptp(hp, axis=0).tolist()}
