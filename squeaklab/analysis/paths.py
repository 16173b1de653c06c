"""Contact point paths, sliding tracks and the head's vibration (the paper's Figs. 5, 6 and 8)."""
from __future__ import annotations

import numpy as np



def unit(vectors) -> np.ndarray:
    v = np.asarray(vectors, dtype=float)
    norm = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.divide(v, norm, out=np.zeros_like(v), where=norm > 0)


def contact_point_on_cup(contact_normal, cup_radius_m: float) -> np.ndarray:
    """Contact point on the cup surface, cup frame (N, 3), m: R_c n."""
    return cup_radius_m * unit(contact_normal)


def cap_edge_circle(pole, coverage_deg: float, cup_radius_m: float, points: int = 721) -> np.ndarray:
    """The bearing cap's edge on the cup's sphere, cup frame (``points``, 3), m: the circle
    ``coverage_deg``/2 from the pole (unit, into the dome), where the seat ends and the rim begins."""
    pole = unit(np.asarray(pole, dtype=float))
    helper = np.eye(3)[int(np.argmin(np.abs(pole)))]
    e1 = unit(np.cross(pole, helper))
    e2 = np.cross(pole, e1)
    half = np.radians(0.5 * coverage_deg)
    phi = np.linspace(0.0, 2.0 * np.pi, points)
    ring = np.cos(phi)[:, None] * e1 + np.sin(phi)[:, None] * e2
    return cup_radius_m * (np.cos(half) * pole + np.sin(half) * ring)


def contact_point_on_head(contact_normal, rotation, head_radius_m: float) -> np.ndarray:
    """Contact point in head (femur) coordinates (N, 3), m: R_b R(t)^T n, with ``rotation``
    the femur's orientation (N, 3, 3), ``gait.femur_rotation`` of the gait angles."""
    return head_radius_m * np.einsum("nji,nj->ni", rotation, unit(contact_normal))


def sliding_track(rotation, head_radius_m: float, start_index: int, contact_normal) -> np.ndarray:
    """Saikko & Calonius: the head point under the contact at ``start_index``, carried with
    the femur (orientation ``rotation``, (N, 3, 3)), in the cup frame (N, 3), m."""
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


def gait_scale_normal(contact_normal, fs: float, cutoff_Hz: float) -> np.ndarray:
    """The contact normal low-passed at ``cutoff_Hz`` (zero-phase 4th-order Butterworth) and
    renormalized: the gait-scale path, without the vibration. The padding is anchored on the
    mean over one cutoff period at each end, so the path does not start with a jump made of
    the vibration's phase there."""
    from .filters import butterworth

    return unit(butterworth(contact_normal, fs, cutoff_Hz, "lowpass", anchor_periods=1.0))


def vibration_amplitude(position_m, fs: float) -> dict:
    """Per-axis vibration of the head center above the gait high-pass: RMS and peak-to-peak, m."""
    from .vibration import highpass

    hp = highpass(position_m, fs)
    return {"rms_m": np.sqrt(np.mean(hp**2, axis=0)).tolist(),
            "peak_to_peak_m": np.ptp(hp, axis=0).tolist()}
