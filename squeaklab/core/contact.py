"""The head's contact with the cup as the integration sees it: its events, not its forces
(those are ``model.evaluate``'s). The loop and the methods know the contact only through this
module (the role of the ``events`` of scipy's ``solve_ivp``):

- ``depth(y, model)``: how far the head is into the contact, m (> 0: touching; the event
  function, whose upward zero crossing is an onset). A trial step reports the deepest value
  over its stages, so a contact felt only by a stage is not missed.
- ``onset_fraction``: where in a step the depth crossed zero, on the step's interpolant.
- ``begin(t, y, model, counters, onsets)``: a contact starts at (t, y); returns what the contact
  carries from one step to the next until it ends (``carried``: delta-dot(-), eq. 28, which the
  impact laws' dissipation is set by) and the step to start it with. The loop keeps ``carried``
  and hands it to the model at every evaluation; nothing else reads it.

The loop checks for an onset (the depth crossing 0 upwards, eq. 28) after every accepted step
of free flight, finds the crossing by bisection on the step's interpolant, and redoes the step up
to it, so that the state at the onset, and what the contact carries, come out of free flight.

Two zones (docs/model.md, "The rim"): the liner's bearing surface is a spherical cap of half-angle
theta_e about the pole a, and it ends in a convex edge, a torus of tube radius r_e whose centre
circle lies R_c + r_e from the cup centre at the cap's edge angle. While the head centre's direction
is on the cap (angle from the pole <= theta_e) it touches the seat: delta = |p| - c along
n = p/|p|. Past it, it touches the edge: delta = R_b + r_e - |q - p| along n = (q - p)/|q - p|,
q the nearest point of the centre circle. At the cap's edge the two depths and normals are the
same, so the depth is continuous with its gradient. The stiffness is not: the seat conforms
(R* ~ 5 m), the edge does not (R_b against r_e across it). ``geometry`` blends the two by the
share of the seat's Hertz patch (radius sqrt(R* delta)) that still lies on the cap, so the force is
continuous (and its slope) as the patch crosses the edge.
"""
from __future__ import annotations

import math

from . import layout as L
from .common import hermite
from .jit import inline_kernel, kernel

# an onset found right at the start of a step still advances time by this fraction of it
MIN_ONSET_FRACTION = 1e-6


@inline_kernel
def head_distance(y):
    """|p|: the head centre's distance from the cup's, m."""
    px, py, pz = y[L.Y_HEAD_POSITION], y[L.Y_HEAD_POSITION + 1], y[L.Y_HEAD_POSITION + 2]
    return math.sqrt(px * px + py * py + pz * pz)


@inline_kernel
def on_cap(y, r, model):
    """Whether the head centre (at distance ``r``) points at the liner's cap (the seat's zone)."""
    pole = L.CUP_POLE
    p = L.Y_HEAD_POSITION
    along = y[p] * model[pole] + y[p + 1] * model[pole + 1] + y[p + 2] * model[pole + 2]
    return along >= r * model[L.CAP_EDGE_COS]


@inline_kernel
def depth(y, model):
    """delta of the head at state ``y`` in the zone it is in (negative: free flight), m: |p| - c on
    the seat, R_b + r_e - |q - p| on the edge."""
    r = head_distance(y)
    if on_cap(y, r, model):
        return r - model[L.CLEARANCE_M]
    return edge_depth(y, r, model)


@kernel
def edge_depth(y, r, model):
    """``depth`` past the cap: a call, not inlined, so that the integrator's loops, which ask for
    the depth at every step, carry the edge's arithmetic only as a branch."""
    _, _, _, _, delta, _, _, _ = edge_point(y, r, model)
    return delta


@inline_kernel
def meridian(y, r, model):
    """(rho_x, rho_y, rho_z, |p_perp|): the unit vector from the pole's axis toward the head centre,
    perpendicular to the axis, and the centre's distance from the axis (on the axis: any
    perpendicular, distance 0)."""
    pole = L.CUP_POLE
    p = L.Y_HEAD_POSITION
    ax, ay, az = model[pole], model[pole + 1], model[pole + 2]
    along = y[p] * ax + y[p + 1] * ay + y[p + 2] * az
    qx, qy, qz = y[p] - along * ax, y[p + 1] - along * ay, y[p + 2] - along * az
    off = math.sqrt(qx * qx + qy * qy + qz * qz)
    if off > 1e-12 * (r + model[L.CUP_RADIUS_M]):
        return qx / off, qy / off, qz / off, off
    # on the axis: the direction of the largest perpendicular of a coordinate axis
    if abs(ax) < 0.9:
        qx, qy, qz = 1.0 - ax * ax, -ax * ay, -ax * az
    else:
        qx, qy, qz = -ay * ax, 1.0 - ay * ay, -ay * az
    norm = math.sqrt(qx * qx + qy * qy + qz * qz)
    return qx / norm, qy / norm, qz / norm, 0.0


@inline_kernel
def edge_point(y, r, model):
    """The edge's contact for a head centre past the cap: (n_x, n_y, n_z, |q - p|, delta, beta,
    |p_perp|, rho-hat . n) with q the nearest point of the edge's centre circle, n = (q - p)/|q - p|
    and beta the contact's angle on the tube from where it meets the seat (toward the rim face)."""
    pole = L.CUP_POLE
    p = L.Y_HEAD_POSITION
    rx, ry, rz, off = meridian(y, r, model)
    ce, se = model[L.CAP_EDGE_COS], model[L.CAP_EDGE_SIN]
    circle = model[L.RIM_CIRCLE_M]
    ex = ce * model[pole] + se * rx   # e: the cap's edge direction in the head's meridian
    ey = ce * model[pole + 1] + se * ry
    ez = ce * model[pole + 2] + se * rz
    dx, dy, dz = circle * ex - y[p], circle * ey - y[p + 1], circle * ez - y[p + 2]
    dist = math.sqrt(dx * dx + dy * dy + dz * dz)
    nx, ny, nz = dx / dist, dy / dist, dz / dist
    # theta-hat = -sin(theta_e) a + cos(theta_e) rho-hat; n = cos(beta) e - sin(beta) theta-hat
    cos_beta = nx * ex + ny * ey + nz * ez
    sin_beta = -(nx * (ce * rx - se * model[pole]) + ny * (ce * ry - se * model[pole + 1])
                 + nz * (ce * rz - se * model[pole + 2]))
    beta = math.atan2(sin_beta, cos_beta)
    edge_depth = model[L.HEAD_RADIUS_M] + model[L.RIM_RADIUS_M] - dist
    return nx, ny, nz, dist, edge_depth, beta, off, cos_beta


@inline_kernel
def rim_table(model, table, beta):
    """(value, d value / d beta) of a rim table (layout.RIM_*_TABLE: N_RIM_KNOTS values, then their
    slopes) at ``beta``, cubic Hermite between the knots; past the tube's end
    (the rim face, not modelled) it stays at the last knot's value."""
    step = model[L.RIM_ANGLE_STEP]
    last = L.N_RIM_KNOTS - 1
    x = beta / step
    if not x > 0.0:        # and a NaN beta (a non-finite state the loop will report): no index from it
        return model[table], model[table + L.N_RIM_KNOTS]
    if x >= last:
        return model[table + last], 0.0
    i = int(x)
    t = x - i
    y0, y1 = model[table + i], model[table + i + 1]
    m0, m1 = step * model[table + L.N_RIM_KNOTS + i], step * model[table + L.N_RIM_KNOTS + i + 1]
    t2 = t * t
    value = (2.0 * t2 * t - 3.0 * t2 + 1.0) * y0 + (t2 * t - 2.0 * t2 + t) * m0 + (3.0 * t2 - 2.0 * t2 * t) * y1 \
        + (t2 * t - t2) * m1
    slope = ((6.0 * t2 - 6.0 * t) * y0 + (3.0 * t2 - 4.0 * t + 1.0) * m0 + (6.0 * t - 6.0 * t2) * y1
             + (3.0 * t2 - 2.0 * t) * m1) / step
    return value, slope


@inline_kernel
def seat_share(u):
    """The share of a circular patch that lies on the cap when its centre is ``u`` patch radii
    inside the edge (a circular segment's area over the disc's): 1 for u >= 1, 0 for u <= -1."""
    if u >= 1.0:
        return 1.0
    if u <= -1.0:
        return 0.0
    return (math.pi - math.acos(u) + u * math.sqrt(1.0 - u * u)) / math.pi


@inline_kernel
def seat_share_slope(u):
    """d seat_share / d u = 2 sqrt(1 - u^2) / pi (0 outside |u| < 1)."""
    if u >= 1.0 or u <= -1.0:
        return 0.0
    return 2.0 * math.sqrt(1.0 - u * u) / math.pi


@inline_kernel
def seat_guard(y, r, model):
    """(a . p, |p| - c, whether the seat's patch cannot reach the cap's edge): the test that keeps
    every contact far from the edge on the seat's own code, to the bit (layout.SEAT_GUARD_*);
    ``geometry`` and the Jacobian's zone both take it from here."""
    p = L.Y_HEAD_POSITION
    pole = L.CUP_POLE
    along = y[p] * model[pole] + y[p + 1] * model[pole + 1] + y[p + 2] * model[pole + 2]
    seat_depth = r - model[L.CLEARANCE_M]
    return along, seat_depth, along >= r * model[L.SEAT_GUARD_COS] and seat_depth <= model[L.SEAT_GUARD_DEPTH_M]


@inline_kernel
def geometry(y, model):
    """The contact of the head at state ``y``: (delta, n_x, n_y, n_z, K, edge_share, beta).

    delta and n are the zone's (module docstring); K in F_n = K delta^1.5 is
    K_edge + (K_seat - K_edge) s(u), s the seat's share of its Hertz patch (``seat_share``) with
    u = R_c (theta_e - theta) / sqrt(R* delta) and K_edge the edge's elliptical-contact stiffness at
    the contact's beta (on the cap, at beta = 0); edge_share is the share of F_n the edge carries,
    (1 - s) K_edge / K. Far from the edge (the seat's patch cannot reach it) this is the seat's
    contact exactly, with no more work than the seat's."""
    p = L.Y_HEAD_POSITION
    r = head_distance(y)
    along, seat_depth, seated = seat_guard(y, r, model)
    if seated:
        if r > 0.0:
            inv_r = 1.0 / r
            return seat_depth, y[p] * inv_r, y[p + 1] * inv_r, y[p + 2] * inv_r, model[L.STIFFNESS_N_M15], 0.0, 0.0
        return seat_depth, 0.0, 0.0, 0.0, model[L.STIFFNESS_N_M15], 0.0, 0.0
    delta, nx, ny, nz, stiffness, edge_share, beta, _, _, _, _ = edge_geometry(y, r, along, model)
    return delta, nx, ny, nz, stiffness, edge_share, beta


@kernel
def edge_geometry(y, r, along, model):
    """``geometry`` near the edge, with what its derivative needs: (delta, n_x, n_y, n_z, K,
    edge_share, beta, u, K_edge, dK_edge/dbeta, |q - p|; the last 0 on the cap). A call rather
    than inlined: the seat's path in the right-hand side stays as short as before the rim (inlined,
    the default cycle's RKF45 integration measured 17 % slower than before the rim; called, within
    3 %)."""
    p = L.Y_HEAD_POSITION
    k_seat = model[L.STIFFNESS_N_M15]
    if along >= r * model[L.CAP_EDGE_COS]:
        inv_r = 1.0 / r
        delta = r - model[L.CLEARANCE_M]
        nx, ny, nz = y[p] * inv_r, y[p + 1] * inv_r, y[p + 2] * inv_r
        beta, dist = 0.0, 0.0
    else:
        nx, ny, nz, dist, delta, beta, _, _ = edge_point(y, r, model)
    k_edge, k_edge_slope = rim_table(model, L.RIM_STIFFNESS_TABLE, beta)
    if delta <= 0.0:
        return delta, nx, ny, nz, k_seat, 0.0, beta, 1.0, k_edge, k_edge_slope, dist
    theta = math.acos(min(1.0, max(-1.0, along / r)))
    u = model[L.CUP_RADIUS_M] * (model[L.CAP_EDGE_ANGLE] - theta) / math.sqrt(model[L.EFFECTIVE_RADIUS_M] * delta)
    share = seat_share(u)
    if share == 1.0:
        return delta, nx, ny, nz, k_seat, 0.0, beta, u, k_edge, k_edge_slope, dist
    stiffness = k_edge + (k_seat - k_edge) * share
    return delta, nx, ny, nz, stiffness, (1.0 - share) * k_edge / stiffness, beta, u, k_edge, k_edge_slope, dist


@inline_kernel
def onset_fraction(h, y, f0, y1, f1, model, y_interp):
    """Fraction of the step at which the depth crosses 0, by bisection on the interpolant."""
    lo = 0.0
    hi = 1.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        hermite(mid, h, y, f0, y1, f1, y_interp)
        if depth(y_interp, model) > 0.0:
            hi = mid
        else:
            lo = mid
    return max(hi, MIN_ONSET_FRACTION)


@inline_kernel
def begin(t, y, model, counters, onsets):
    """What the contact that starts at (t, y) carries (its delta-dot(-), floored at
    ``IMPACT_VELOCITY_FLOOR_M_S`` so that a grazing start does not make an impact law's
    dissipation blow up), logged; and the step to start it with: a tenth of (Hertz peak
    penetration at this speed) / speed, about 1/30 of the impact, so the first steps resolve it."""
    v = L.Y_HEAD_VELOCITY
    p = L.Y_HEAD_POSITION
    _, nx, ny, nz, stiffness, _, _ = geometry(y, model)
    r = head_distance(y)
    if on_cap(y, r, model):      # n = p/|p|: the rate as p.v/|p|
        rate = (y[p] * y[v] + y[p + 1] * y[v + 1] + y[p + 2] * y[v + 2]) / r
    else:
        rate = y[v] * nx + y[v + 1] * ny + y[v + 2] * nz
    floor = model[L.IMPACT_VELOCITY_FLOOR_M_S]
    carried = rate if rate > floor else floor
    count = counters[L.COUNT_CONTACT_ONSETS]
    if count < onsets.shape[0]:
        onsets[count, L.ONSET_TIME_S] = t
        onsets[count, L.ONSET_APPROACH_M_S] = rate
        onsets[count, L.ONSET_IMPACT_VELOCITY_M_S] = carried
    counters[L.COUNT_CONTACT_ONSETS] = count + 1
    peak = (1.25 * model[L.MASS_KG] * carried * carried / stiffness) ** 0.4
    return carried, 0.1 * peak / carried
