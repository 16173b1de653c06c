"""A plain-Python (numpy, no numba) right-hand side of the same model.

Written separately from ``squeaklab.core`` on purpose: it is the independent half of the
cross-check against scipy's ``solve_ivp`` and the baseline of the speed benchmark. It
reads the same inputs (config and forcing table) but shares no code with the core.
"""
from __future__ import annotations

import math

import numpy as np

from squeaklab.inputs.parameters import derive


class ReferenceModel:
    """``f(t, y)`` of eq. 31 for a fixed delta-dot(-) (a window inside one contact)."""

    def __init__(self, cfg, forcing_table: np.ndarray, knots_per_s: float,
                 impact_velocity_m_s: float):
        d = derive(cfg)
        self.mass = d.head_mass_kg
        self.stiffness = d.contact_stiffness_N_m1_5
        self.head_radius = cfg.implant.head_radius_m
        self.clearance = cfg.implant.radial_clearance_m
        self.gravity = -cfg.gait.gravity_m_s2
        self.contact = cfg.contact.as_dict()
        self.friction = cfg.friction.as_dict()
        self.support_damping = cfg.support.damping_N_s_m
        self.table = forcing_table
        self.knots_per_s = knots_per_s
        self.impact_velocity = impact_velocity_m_s

    def forcing(self, t: float) -> list[float]:
        u = t * self.knots_per_s
        whole = math.floor(u)
        row = self.table[int(whole) % self.table.shape[0]].tolist()
        s = u - whole
        return [((c0 * s + c1) * s + c2) * s + c3 for c0, c1, c2, c3 in row]

    def mu(self, speed: float) -> float:
        fr = self.friction
        if fr["law"] == "none":
            return 0.0
        peak = fr["static"] if fr["law"] == "stribeck" else fr["dynamic"]
        v0 = fr["v0_m_s"]
        if speed < v0:
            return peak * (1.0 - ((speed - v0) / v0) ** 2)
        if fr["law"] == "coulomb":
            return peak
        return fr["dynamic"] + (peak - fr["dynamic"]) * math.exp(-fr["xi_s_m"] * (speed - v0))

    def normal_force(self, delta: float, delta_rate: float) -> float:
        if delta <= 0.0:
            return 0.0
        e = self.contact["restitution"]
        # Hunt-Crossley's damping is the materials' alpha; the impact laws' scales with 1 / delta-dot(-)
        damping_s_m = {"hertz": 0.0,
                       "hunt-crossley": 1.5 * self.contact["damping_s_m"],
                       "lankarani-nikravesh": 3.0 * (1.0 - e * e) / 4.0 / self.impact_velocity,
                       "flores": 8.0 * (1.0 - e) / (5.0 * e) / self.impact_velocity}[self.contact["model"]]
        force = self.stiffness * delta**1.5 * (1.0 + damping_s_m * delta_rate)
        return max(force, 0.0)

    def __call__(self, t: float, y) -> np.ndarray:
        x, y_, z, vx, vy, vz = (float(q) for q in y)
        lx, ly, lz, wx, wy, wz = self.forcing(t)
        r = math.sqrt(x * x + y_ * y_ + z * z)
        nx, ny, nz = (x / r, y_ / r, z / r) if r > 0 else (0.0, 0.0, 0.0)
        rate = vx * nx + vy * ny + vz * nz
        fn = self.normal_force(r - self.clearance, rate)
        rb = self.head_radius
        # v_t = v - (v.n) n + R_b (omega x n)
        tx = vx - rate * nx + rb * (wy * nz - wz * ny)
        ty = vy - rate * ny + rb * (wz * nx - wx * nz)
        tz = vz - rate * nz + rb * (wx * ny - wy * nx)
        speed = math.sqrt(tx * tx + ty * ty + tz * tz)
        k = -self.mu(speed) * fn / speed if (fn > 0 and speed > 0) else 0.0
        m, c = self.mass, self.support_damping
        return np.array([vx, vy, vz, (lx - fn * nx + k * tx - c * vx) / m,
                         (ly - fn * ny + k * ty - c * vy) / m,
                         (lz - fn * nz + k * tz - c * vz) / m + self.gravity])


def central_difference_jacobian(problem, y, carried, t=0.1):
    """d(y_dot)/dy of the rigid head's 6 states by central differences of the compiled right-hand
    side (steps 1e-12 m on positions, 1e-8 m/s on velocities): what an analytic Jacobian is checked
    against."""
    from squeaklab import core

    numeric = np.empty((6, 6))
    for j in range(6):
        h = 1e-12 if j < 3 else 1e-8
        plus, minus, dp, dm = y.copy(), y.copy(), np.empty(6), np.empty(6)
        plus[j] += h
        minus[j] -= h
        core.derivative(t, plus, carried, problem, dp)
        core.derivative(t, minus, carried, problem, dm)
        numeric[:, j] = (dp - dm) / (2 * h)
    return numeric
