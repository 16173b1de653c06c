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

import math

import numpy as np
from scipy.optimize import brentq
from scipy.special import ellipe, ellipkm1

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


def hertz_elliptical(curvature_a_1_m: float, curvature_b_1_m: float, modulus_Pa: float) -> tuple[float, float]:
    """Hertz's solution for two bodies whose gap is x^2/(2 R_a) + y^2/(2 R_b) (``curvature_*``: the
    principal relative curvatures 1/R_a <= 1/R_b, 1/m; ``modulus_Pa``: E*): (K in F = K delta^1.5,
    N/m^1.5; C in a b = C F^(2/3), m^2/N^(2/3)).

    With A = 1/(2 R_a), B = 1/(2 R_b) and the ellipse's semi-axes a >= b, k = b/a, e^2 = 1 - k^2
    (Johnson 1985, eqs. 4.39-4.41): B/A = (E(e)/k^2 - K(e)) / (K(e) - E(e)),
    A = 3 F (K - E) / (2 pi E* e^2 a^3) and delta = 3 F K(e) / (2 pi a E*). K(e) is taken as
    ``ellipkm1(k^2)`` so that the very long patches of a conformal rim (k ~ 1e-3) keep their digits.
    """
    a_curv, b_curv = 0.5 * curvature_a_1_m, 0.5 * curvature_b_1_m
    if not 0.0 < a_curv <= b_curv:
        raise ValueError(f"relative curvatures must satisfy 0 < 1/R_a <= 1/R_b, got {curvature_a_1_m}, "
                         f"{curvature_b_1_m}")
    ratio = b_curv / a_curv
    if ratio < 1.0 + 1e-9:        # circular: K = 4/3 E* sqrt(R), a^2 = R delta
        radius = 1.0 / (2.0 * a_curv)
        stiffness = 4.0 / 3.0 * modulus_Pa * math.sqrt(radius)
        return stiffness, (0.75 * radius / modulus_Pa) ** (2.0 / 3.0)

    def excess(log_k2):
        k2 = math.exp(log_k2)
        big_k, big_e = float(ellipkm1(k2)), float(ellipe(1.0 - k2))
        return (big_e / k2 - big_k) / (big_k - big_e) - ratio

    k2 = math.exp(brentq(excess, -80.0, math.log(1.0 - 1e-12), xtol=1e-14, rtol=1e-14))
    e2 = 1.0 - k2
    big_k, big_e = float(ellipkm1(k2)), float(ellipe(e2))
    a_per_f13 = (3.0 * (big_k - big_e) / (2.0 * math.pi * modulus_Pa * e2 * a_curv)) ** (1.0 / 3.0)
    delta_per_f23 = 3.0 * big_k / (2.0 * math.pi * a_per_f13 * modulus_Pa)
    return delta_per_f23 ** -1.5, a_per_f13 * a_per_f13 * math.sqrt(k2)


def edge_curvatures(beta_rad: float, head_radius_m: float, cup_radius_m: float, rim_radius_m: float,
                    edge_angle_rad: float) -> tuple[float, float]:
    """The head-on-edge relative principal curvatures (along the rim, across it), 1/m, at beta."""
    circle = (cup_radius_m + rim_radius_m) * math.sin(edge_angle_rad)
    tilt = math.sin(edge_angle_rad - beta_rad)
    along = 1.0 / head_radius_m - tilt / (circle - rim_radius_m * tilt)
    return along, 1.0 / head_radius_m + 1.0 / rim_radius_m


def edge_contact(beta_rad: float, head_radius_m: float, cup_radius_m: float, rim_radius_m: float,
                 edge_angle_rad: float, modulus_Pa: float) -> tuple[float, float]:
    """(K, C) of the head on the edge at beta (``hertz_elliptical`` of ``edge_curvatures``)."""
    along, across = edge_curvatures(beta_rad, head_radius_m, cup_radius_m, rim_radius_m, edge_angle_rad)
    return hertz_elliptical(along, across, modulus_Pa)


def rim_tables(head_radius_m: float, cup_radius_m: float, rim_radius_m: float, edge_angle_rad: float,
               modulus_Pa: float) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """(knot spacing in beta, rad; K and dK/dbeta at the knots; C and dC/dbeta there): the core's
    tables (layout.RIM_*), knots from beta = 0 (the seat) to theta_e (the tube meets the rim face).
    The slopes are central differences of the exact solution over a thousandth of a knot."""
    step = edge_angle_rad / (L.N_RIM_KNOTS - 1)
    knots = step * np.arange(L.N_RIM_KNOTS)
    args = (head_radius_m, cup_radius_m, rim_radius_m, edge_angle_rad, modulus_Pa)
    values = np.array([edge_contact(b, *args) for b in knots])
    h = 1e-3 * step
    lower = np.maximum(knots - h, 0.0)
    slopes = (np.array([edge_contact(b, *args) for b in knots + h])
              - np.array([edge_contact(b, *args) for b in lower])) / (knots + h - lower)[:, None]
    return step, values[:, 0], slopes[:, 0], values[:, 1], slopes[:, 1]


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
    NaN where there is no such rest: the load keeps the head in the seat."""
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

    def place(phi, beta, delta):
        rho = math.cos(phi) * side + math.sin(phi) * other
        e = math.cos(edge_angle) * pole + math.sin(edge_angle) * rho
        theta = -math.sin(edge_angle) * pole + math.cos(edge_angle) * rho
        n = math.cos(beta) * e - math.sin(beta) * theta
        return (rc + re) * e - (rb + re - delta) * n, n

    def imbalance(x, delta=0.0):
        p, n = place(x[0], x[1], delta)
        s = float(p @ lateral)
        spring = max(0.0, gait.spring_preload_N + gait.spring_stiffness_N_m * (gait.mismatch_m - s))
        net = load + spring * lateral
        return np.cross(net, n) / max(np.linalg.norm(net), 1e-12)

    start = [0.0, 1e-3]
    x = least_squares(imbalance, start, bounds=([-math.pi, 0.0], [math.pi, edge_angle]), xtol=1e-15,
                      ftol=1e-15, gtol=1e-15).x
    for _ in range(3):      # the indentation the rest force makes, then the rest again
        p, _ = place(x[0], x[1], 0.0)
        s = float(p @ lateral)
        spring = max(0.0, gait.spring_preload_N + gait.spring_stiffness_N_m * (gait.mismatch_m - s))
        force = float(np.linalg.norm(load + spring * lateral))
        k, _ = edge_contact(x[1], rb, rc, re, edge_angle, d.effective_modulus_Pa)
        delta = (force / k) ** (2.0 / 3.0)
        x = least_squares(imbalance, x, bounds=([-math.pi, 0.0], [math.pi, edge_angle]), args=(delta,),
                          xtol=1e-15, ftol=1e-15, gtol=1e-15).x
    p, _ = place(x[0], x[1], delta)
    s = float(p @ lateral)
    if gait.spring_preload_N + gait.spring_stiffness_N_m * (gait.mismatch_m - s) <= 0.0 or \
            np.linalg.norm(imbalance(x, delta)) > 1e-6:
        return math.nan, math.nan, np.full(3, math.nan)     # the head stays in the seat
    return float(x[1]), s, p
