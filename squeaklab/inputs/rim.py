"""The liner's rim as the core sees it: where the cap is, and the edge's Hertz elliptical contact.

The bearing surface is a spherical cap of half the coverage angle about the cup's pole; it ends
in a convex edge of radius r_e (the chamfer or fillet between the bearing surface and the rim
face): a torus whose tube meets the sphere tangentially at the cap's edge. A head on that edge is
a convex sphere on a convex-concave torus. Its principal relative curvatures at a contact an
angle beta round the tube from the seat (docs/model.md, "The rim") are

    across the rim:  1/R_b + 1/r_e
    along the rim:   1/R_b - sin(theta_e - beta) / (rho_c - r_e sin(theta_e - beta))

with rho_c = (R_c + r_e) sin(theta_e) the tube's centre-circle radius (at beta = 0 the second is the
seat's own 1/R_b - 1/R_c). Hertz's elliptical solution (Johnson 1985, Contact Mechanics, 4.2) then
gives F = K(beta) delta^1.5 and the patch's semi-axes a b = C(beta) F^(2/3); the core interpolates
both from the tables made here (``rim_tables``).
"""
from __future__ import annotations

import functools
import math

import numpy as np

from ..core import layout as L

# the seat's patch cannot reach the edge while its centre is this far from it and its radius
# smaller: the core's fast path (layout.SEAT_GUARD_*); 20 deg admits ~9 kN on a 32 mm head
SEAT_GUARD_DEG = 20.0


def cup_pole(inclination_deg: float, anteversion_deg: float) -> np.ndarray:
    """Unit vector from the cup center to its pole (into the dome), pelvis frame.

    Radiographic angles (Murray 1993): the cup's opening axis, pointing out of the cup,
    makes ``anteversion`` with the coronal plane, and its coronal projection makes
    ``inclination`` with the body's long axis. The pole is its opposite.
    """
    ri, ra = math.radians(inclination_deg), math.radians(anteversion_deg)
    opening = np.array([-math.cos(ra) * math.sin(ri), math.sin(ra), -math.cos(ra) * math.cos(ri)])
    return -opening


def complete_elliptic(k2) -> tuple[np.ndarray, np.ndarray]:
    """K(e) and E(e), the complete elliptic integrals of the first and second kind, for the
    complementary parameter k^2 = 1 - e^2 (array), by the arithmetic-geometric mean (Abramowitz &
    Stegun 17.6): exact to rounding even for k ~ 1e-6, and without scipy, whose import would cost a
    run half a second."""
    k2 = np.asarray(k2, dtype=float)
    a, b = np.ones_like(k2), np.sqrt(k2)
    c2_sum = 0.5 * (1.0 - k2)           # 2^(n-1) c_n^2 for n = 0, c_0^2 = e^2
    weight = 0.5
    for _ in range(40):
        c = 0.5 * (a - b)
        a, b = 0.5 * (a + b), np.sqrt(a * b)
        weight *= 2.0
        c2_sum = c2_sum + weight * c * c
        if np.all(np.abs(c) <= 1e-17 * a):
            break
    big_k = math.pi / (2.0 * a)
    return big_k, big_k * (1.0 - c2_sum)


def _log_ratio(log_k2):
    """log(B/A) of the ellipse whose k^2 = exp(log_k2) (Johnson 1985, eq. 4.39)."""
    k2 = np.exp(log_k2)
    big_k, big_e = complete_elliptic(k2)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.log((big_e / k2 - big_k) / (big_k - big_e))


def _log_aspect_squared(log_ratio):
    """log k^2 of the contact ellipse for log(B/A): secant steps from Hamrock & Brewe's fit
    k = (1.0339 (B/A)^0.636)^-1, inside a bracket that each step narrows (log(B/A) falls as k^2
    grows), until a step moves it less than 1e-13 (~8 steps where a bisection takes ~60; this runs for
    every model a process builds)."""
    low, high = np.full(log_ratio.shape, -80.0), np.full(log_ratio.shape, math.log1p(-1e-12))
    guess = np.clip(-2.0 * (math.log(1.0339) + 0.636 * log_ratio), low + 1.0, high - 1e-6)
    previous, residual_previous = guess + 1e-3, _log_ratio(guess + 1e-3) - log_ratio
    current = guess
    done = np.zeros(log_ratio.shape, dtype=bool)
    for _ in range(60):
        residual = _log_ratio(current) - log_ratio
        low = np.where(residual > 0.0, current, low)
        high = np.where(residual > 0.0, high, current)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = current - residual * (current - previous) / (residual - residual_previous)
        # outside the bracket (or a flat or broken slope): halve the bracket instead
        step = np.where(np.isfinite(step) & (step >= low) & (step <= high), step, 0.5 * (low + high))
        step = np.where(done | (residual == 0.0), current, step)      # a converged root stays
        done |= np.abs(step - current) <= 1e-13
        if done.all():
            return step
        previous, residual_previous, current = current, residual, step
    return current


def hertz_elliptical(curvature_a_1_m, curvature_b_1_m, modulus_Pa: float) -> tuple[np.ndarray, np.ndarray]:
    """Hertz's solution for two bodies whose gap is x^2/(2 R_a) + y^2/(2 R_b) (``curvature_*``: the
    principal relative curvatures 1/R_a <= 1/R_b, 1/m, arrays alike; ``modulus_Pa``: E*): (K in
    F = K delta^1.5, N/m^1.5; C in a b = C F^(2/3), m^2/N^(2/3)).

    With A = 1/(2 R_a), B = 1/(2 R_b) and the ellipse's semi-axes a >= b, k = b/a, e^2 = 1 - k^2
    (Johnson 1985, eqs. 4.39-4.41): B/A = (E(e)/k^2 - K(e)) / (K(e) - E(e)),
    A = 3 F (K - E) / (2 pi E* e^2 a^3) and delta = 3 F K(e) / (2 pi a E*). k^2 by secant steps
    on its logarithm (``_log_aspect_squared``), all curvature pairs at once."""
    a_curv = 0.5 * np.asarray(curvature_a_1_m, dtype=float)
    b_curv = 0.5 * np.asarray(curvature_b_1_m, dtype=float)
    if np.any(~(a_curv > 0.0)) or np.any(a_curv > b_curv):
        raise ValueError("relative curvatures must satisfy 0 < 1/R_a <= 1/R_b")
    ratio = b_curv / a_curv
    round_ = ratio < 1.0 + 1e-9              # circular: Hertz's own formulas below
    k2 = np.exp(_log_aspect_squared(np.log(np.where(round_, 2.0, ratio))))
    e2 = 1.0 - k2
    big_k, big_e = complete_elliptic(k2)
    a_per_f13 = (3.0 * (big_k - big_e) / (2.0 * math.pi * modulus_Pa * e2 * a_curv)) ** (1.0 / 3.0)
    delta_per_f23 = 3.0 * big_k / (2.0 * math.pi * a_per_f13 * modulus_Pa)
    stiffness, patch = delta_per_f23 ** -1.5, a_per_f13 * a_per_f13 * np.sqrt(k2)
    # circular (B/A within 1e-9 of 1): K = 4/3 E* sqrt(R), a b = a^2 = (3 R / (4 E*))^(2/3) F^(2/3)
    radius = 1.0 / (2.0 * a_curv)
    stiffness = np.where(round_, 4.0 / 3.0 * modulus_Pa * np.sqrt(radius), stiffness)
    patch = np.where(round_, (0.75 * radius / modulus_Pa) ** (2.0 / 3.0), patch)
    return stiffness, patch


def edge_curvatures(beta_rad, head_radius_m: float, cup_radius_m: float, rim_radius_m: float,
                    edge_angle_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """The head-on-edge relative principal curvatures (along the rim, across it), 1/m, at beta
    (an array or a number)."""
    circle = (cup_radius_m + rim_radius_m) * math.sin(edge_angle_rad)
    tilt = np.sin(edge_angle_rad - np.asarray(beta_rad, dtype=float))
    along = 1.0 / head_radius_m - tilt / (circle - rim_radius_m * tilt)
    return along, np.full(along.shape, 1.0 / head_radius_m + 1.0 / rim_radius_m)


def edge_contact(beta_rad, head_radius_m: float, cup_radius_m: float, rim_radius_m: float,
                 edge_angle_rad: float, modulus_Pa: float) -> tuple[np.ndarray, np.ndarray]:
    """(K, C) of the head on the edge at beta (``hertz_elliptical`` of ``edge_curvatures``)."""
    along, across = edge_curvatures(beta_rad, head_radius_m, cup_radius_m, rim_radius_m, edge_angle_rad)
    return hertz_elliptical(along, across, modulus_Pa)


@functools.lru_cache(maxsize=32)
def rim_tables(head_radius_m: float, cup_radius_m: float, rim_radius_m: float, edge_angle_rad: float,
               modulus_Pa: float) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """(knot spacing in beta, rad; K and dK/dbeta at the knots; C and dC/dbeta there): the core's
    tables (layout.RIM_*), knots from beta = 0 (the seat) to theta_e (the tube meets the rim face).
    The slopes are central differences of the exact solution over a thousandth of a knot. Kept
    per geometry (read-only): a friction search or a sweep builds the same rim many times."""
    step = edge_angle_rad / (L.N_RIM_KNOTS - 1)
    knots = step * np.arange(L.N_RIM_KNOTS)
    args = (head_radius_m, cup_radius_m, rim_radius_m, edge_angle_rad, modulus_Pa)
    stiffness, patch = edge_contact(knots, *args)
    h = 1e-3 * step
    lower = np.maximum(knots - h, 0.0)
    (k_up, c_up), (k_down, c_down) = edge_contact(knots + h, *args), edge_contact(lower, *args)
    span = knots + h - lower
    tables = (stiffness, (k_up - k_down) / span, patch, (c_up - c_down) / span)
    for table in tables:
        table.setflags(write=False)
    return (step, *tables)


def fill_rim(model: np.ndarray, cfg, derived) -> None:
    """The rim's entries of the core's parameter vector (layout CUP_POLE ... RIM_PATCH_TABLE)."""
    imp = cfg.implant
    edge_angle = math.radians(0.5 * imp.cup_coverage_deg)
    rc = derived.cup_radius_m
    model[L.CUP_POLE:L.CUP_POLE + 3] = cup_pole(imp.cup_inclination_deg, imp.cup_anteversion_deg)
    model[L.CAP_EDGE_COS] = math.cos(edge_angle)
    model[L.CAP_EDGE_SIN] = math.sin(edge_angle)
    model[L.CAP_EDGE_ANGLE] = edge_angle
    model[L.CUP_RADIUS_M] = rc
    model[L.RIM_RADIUS_M] = imp.rim_radius_m
    model[L.RIM_CIRCLE_M] = rc + imp.rim_radius_m
    guard = math.radians(min(SEAT_GUARD_DEG, 0.5 * imp.cup_coverage_deg))
    model[L.SEAT_GUARD_COS] = math.cos(edge_angle - guard)
    model[L.SEAT_GUARD_DEPTH_M] = (rc * guard) ** 2 / derived.effective_radius_m
    step, stiffness, stiffness_slopes, patch, patch_slopes = rim_tables(
        imp.head_radius_m, rc, imp.rim_radius_m, edge_angle, derived.effective_modulus_Pa)
    model[L.RIM_ANGLE_STEP] = step
    n = L.N_RIM_KNOTS
    for table, values, slopes in ((L.RIM_STIFFNESS_TABLE, stiffness, stiffness_slopes),
                                  (L.RIM_PATCH_TABLE, patch, patch_slopes)):
        model[table:table + n] = values
        model[table + n:table + 2 * n] = slopes


def fill_rig(model: np.ndarray, cfg) -> None:
    """The rig's medial-lateral spring (layout RIG_*): on with the ISO 14242-4 preset, pushing the
    head laterally (-x of the pelvis frame, docs/model.md "Frames")."""
    gait = cfg.gait
    on = gait.preset == "iso14242-4" and not gait.file
    model[L.RIG_ON] = 1.0 if on else 0.0
    model[L.RIG_DIRECTION:L.RIG_DIRECTION + 3] = (-1.0, 0.0, 0.0)
    model[L.RIG_STIFFNESS_N_M] = gait.spring_stiffness_N_m if on else 0.0
    model[L.RIG_PRELOAD_N] = gait.spring_preload_N if on else 0.0
    model[L.RIG_MISMATCH_M] = gait.mismatch_m if on else 0.0


def rim_rest(cfg, load_N, derived=None) -> tuple[float, float, np.ndarray]:
    """Where the head rests on the edge under ``load_N`` (N, cup frame) and the rig's spring,
    without friction or gravity: (beta, rad; its lateral displacement s, m; the head centre p, m).

    Statics of the rigid geometry (an independent check of the integrated run): on the edge the
    head centre sits at q - (R_b + r_e - delta) n(beta) in the meridian of azimuth phi, and the net
    force T = load + F_spring(s) must lie along n; (phi, beta) solve T x n = 0 from the lateral
    meridian, on the branch nearest the seat (the far one, near the load's own direction, is where
    the spring has let go). delta, ~1 um against a separation of ~0.5 mm, is taken from K(beta).
    Where there is no such rest, beta is NaN and s is 0 (the load keeps the head seated) or inf (the
    spring pushes it over the rim)."""
    from scipy.optimize import least_squares

    from .parameters import derive

    d = derived if derived is not None else derive(cfg)
    imp, gait = cfg.implant, cfg.gait
    pole = cup_pole(imp.cup_inclination_deg, imp.cup_anteversion_deg)
    edge_angle = math.radians(0.5 * imp.cup_coverage_deg)
    rc, rb, re = d.cup_radius_m, imp.head_radius_m, imp.rim_radius_m
    lateral = np.array([-1.0, 0.0, 0.0])
    side = lateral - (lateral @ pole) * pole
    side /= np.linalg.norm(side)
    other = np.cross(pole, side)
    load = np.asarray(load_N, dtype=float)

    def spring(s):       # the rig's push at lateral displacement s (core.model.rig_force)
        return max(0.0, gait.spring_preload_N + gait.spring_stiffness_N_m * (gait.mismatch_m - s))

    def place(phi, beta, delta):
        rho = math.cos(phi) * side + math.sin(phi) * other
        e = math.cos(edge_angle) * pole + math.sin(edge_angle) * rho
        theta = -math.sin(edge_angle) * pole + math.cos(edge_angle) * rho
        n = math.cos(beta) * e - math.sin(beta) * theta
        return (rc + re) * e - (rb + re - delta) * n, n

    def imbalance(x, delta=0.0):
        p, n = place(x[0], x[1], delta)
        net = load + spring(float(p @ lateral)) * lateral
        return np.cross(net, n) / max(np.linalg.norm(net), 1e-12)

    start = [0.0, 1e-3]
    x = least_squares(imbalance, start, bounds=([-math.pi, 0.0], [math.pi, edge_angle]), xtol=1e-15,
                      ftol=1e-15, gtol=1e-15).x
    for _ in range(3):      # the indentation the rest force makes, then the rest again
        p, _ = place(x[0], x[1], 0.0)
        force = float(np.linalg.norm(load + spring(float(p @ lateral)) * lateral))
        k, _ = edge_contact(x[1], rb, rc, re, edge_angle, d.effective_modulus_Pa)
        delta = (force / float(k)) ** (2.0 / 3.0)
        x = least_squares(imbalance, x, bounds=([-math.pi, 0.0], [math.pi, edge_angle]), args=(delta,),
                          xtol=1e-15, ftol=1e-15, gtol=1e-15).x
    p, _ = place(x[0], x[1], delta)
    s = float(p @ lateral)
    if spring(s) > 0.0 and np.linalg.norm(imbalance(x, delta)) <= 1e-6:
        return float(x[1]), s, p
    # no rest on the edge with the spring pushing: the net force at the cap's edge either points
    # into the cap (the head stays seated) or past it (the spring pushes the head over the rim)
    edge_point, _ = place(0.0, 0.0, 0.0)
    net = load + spring(float(edge_point @ lateral)) * lateral
    seated = net @ pole >= np.linalg.norm(net) * math.cos(edge_angle)
    return math.nan, 0.0 if seated else math.inf, np.full(3, math.nan)
