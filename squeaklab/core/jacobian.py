"""Linearization of the head-in-cup model about steady sliding, compiled.

With the load F and the head's angular velocity Omega frozen, the head center can rest
(p_dot = 0) where the contact force balances the net load: the normal force along -n
and the friction force along -v_t with v_t = R_b Omega x n. The normal is then tilted
from the load by the friction angle atan(mu). ``sliding_head`` places the head there (the
body behind it rests where ``inputs.bodies.Body.rest_state`` says); ``state_jacobian`` is the
exact n x n derivative of the state equation (eq. 31 with the support damping) at any state,
from which the eigenvalues give the growth rate and frequency of small vibrations about the
equilibrium (a complex-eigenvalue stability analysis).

Notation as in ``model.evaluate``: n = p/|p|, P = I - n n^T, delta = |p| - c,
s_n = v.n, v_t = P v + R_b Omega x n, u = v_t/|v_t|, friction = -mu(|v_t|) F_n u.
"""
from __future__ import annotations

import math


from . import layout as L
from . import structure
from .contact import edge_geometry, head_distance, meridian, seat_guard, seat_share, seat_share_slope
from .jit import body_operation, for_body, inline_kernel, kernel
from .model import damping_coefficient, dissipation, friction_coefficient, friction_slope, rig_force
from .statemap import position_entry, velocity_entry

EQUILIBRIUM_ITERATIONS = 400
EQUILIBRIUM_TOLERANCE = 1e-15     # change of the unit normal between iterations
NO_LOAD = -1
NOT_CONVERGED = -2


@kernel
def sliding_head(contact_load, omega, level, model, y):
    """Place the head (``y[:3]``) where the contact carries ``contact_load`` (N, cup frame: the
    gait load less what the body behind the head carries, ``inputs.bodies.Body.contact_load_N``)
    in steady sliding at ``omega`` (rad/s; ``level``: the lubricated law's friction level there):
    the normal tilted from the load by the friction angle, |p| = c + (F_n / K)^(2/3). Returns the
    iterations used, NO_LOAD when there is no net load (the head floats; ``y`` is left as it is),
    or NOT_CONVERGED (no steady sliding: it sticks).
    The body's entries of the state at rest are ``Body.rest_state``'s."""
    fx, fy, fz = contact_load[0], contact_load[1], contact_load[2]
    if fx == 0.0 and fy == 0.0 and fz == 0.0:
        return NO_LOAD
    used, nx, ny, nz, fn = sliding_normal(fx, fy, fz, omega, level, model)
    penetration = (fn / model[L.STIFFNESS_N_M15]) ** (2.0 / 3.0)
    r = model[L.CLEARANCE_M] + penetration
    y[L.Y_HEAD_POSITION] = r * nx
    y[L.Y_HEAD_POSITION + 1] = r * ny
    y[L.Y_HEAD_POSITION + 2] = r * nz
    return used


@inline_kernel
def sliding_normal(fx, fy, fz, omega, level, model):
    """The contact normal and normal force of steady sliding under a net load (fx, fy, fz):
    (iterations used or NOT_CONVERGED, nx, ny, nz, F_n).

    Fixed-point iteration on the unit normal: with sliding direction u(n) and
    mu = mu(R_b |Omega x n|), the balance F = F_n (n + mu u) with u perpendicular to n
    gives F_n = |F| / sqrt(1 + mu^2) and n = F/F_n - mu u(n), renormalized. The plain
    iteration contracts the error by about mu per pass; under-relaxed by 1/(1 + mu_peak)
    it converges to the last bit over the whole ISO and walking gaits for friction up to
    0.6 (tested). It does not converge where the friction angle would carry the normal
    onto the axis of Omega, where sliding stops (high friction under a light load): there
    is no steady *sliding* state, only a stuck one."""
    f = math.sqrt(fx * fx + fy * fy + fz * fz)
    nx, ny, nz = fx / f, fy / f, fz / f
    rb = model[L.HEAD_RADIUS_M]
    fn = f
    # under-relaxed: the plain iteration contracts by about mu and fails above mu ~ 0.7
    if model[L.FRICTION_LAW] == L.FRICTION_LUBRICATED:
        relax = 1.0 / (1.0 + level)
    else:
        relax = 1.0 / (1.0 + max(model[L.MU_STATIC], model[L.MU_DYNAMIC]))
    used = NOT_CONVERGED
    for it in range(EQUILIBRIUM_ITERATIONS):
        wx = rb * (omega[1] * nz - omega[2] * ny)
        wy = rb * (omega[2] * nx - omega[0] * nz)
        wz = rb * (omega[0] * ny - omega[1] * nx)
        speed = math.sqrt(wx * wx + wy * wy + wz * wz)
        mu = friction_coefficient(speed, model, level) if speed > 0.0 else 0.0
        fn = f / math.sqrt(1.0 + mu * mu)
        scale = mu / speed if speed > 0.0 else 0.0
        ax = nx + relax * (fx / fn - scale * wx - nx)
        ay = ny + relax * (fy / fn - scale * wy - ny)
        az = nz + relax * (fz / fn - scale * wz - nz)
        norm = math.sqrt(ax * ax + ay * ay + az * az)
        ax, ay, az = ax / norm, ay / norm, az / norm
        change = abs(ax - nx) + abs(ay - ny) + abs(az - nz)
        nx, ny, nz = ax, ay, az
        if change <= EQUILIBRIUM_TOLERANCE:
            used = it + 1
            break
    return used, nx, ny, nz, fn


@kernel
def state_jacobian(y, load, omega, level, carried, model, body, jac):
    """d(y_dot)/dy (n x n, into ``jac``) of the state equation at ``y`` with the load, the angular
    velocity and the lubricated law's friction level frozen (so the load itself does not depend
    on y)."""
    body_jacobian(y, omega, level, carried, model, body, jac)


@body_operation
def body_jacobian(y, omega, level, carried, model, body, jac):
    """``state_jacobian`` for each body."""


@inline_kernel
def _head_jacobian(model, jac):
    """Zero ``jac``, then the head's kinematics (dp/dt = v) and the support damping on v."""
    n = jac.shape[0]
    for i in range(n):
        for j in range(n):
            jac[i, j] = 0.0
    p, v = L.Y_HEAD_POSITION, L.Y_HEAD_VELOCITY
    for i in range(L.N_HEAD_COORDINATES):
        jac[p + i, v + i] = 1.0
    c_support = model[L.SUPPORT_DAMPING_N_S_M]
    for i in range(L.N_HEAD_COORDINATES):
        jac[v + i, v + i] = -c_support / model[L.MASS_KG]


@for_body(body_jacobian, "rigid")
def _rigid_jacobian(y, omega, level, carried, model, body, jac):
    """The head's 6x6: the support damping and the contact."""
    _head_jacobian(model, jac)
    _add_contact_jacobian(y, omega, level, carried, model, jac, model[L.MASS_KG])


@for_body(body_jacobian, "compliant")
def _compliant_jacobian(y, omega, level, carried, model, body, jac):
    """The head's 6x6 and the stem's spring-damper S = K_s (x_s - p) + C_s (v_s - v): -K_s/m_h,
    -C_s/m_h on the head's own blocks, +K_s/m_h, +C_s/m_h coupling it to the stem body, and the
    stem body's rows (K_s (p - x_s) + C_s (v - v_s)) / m_s."""
    _head_jacobian(model, jac)
    m = model[L.MASS_KG]
    ms = body[L.STEM_MASS_KG]
    p, v = L.Y_HEAD_POSITION, L.Y_HEAD_VELOCITY
    for i in range(3):
        jac[L.Y_STEM_POSITION + i, L.Y_STEM_VELOCITY + i] = 1.0
        for j in range(3):
            k = body[L.STEM_STIFFNESS_N_M + 3 * i + j]
            c = body[L.STEM_DAMPING_N_S_M + 3 * i + j]
            jac[v + i, p + j] -= k / m
            jac[v + i, v + j] -= c / m
            jac[v + i, L.Y_STEM_POSITION + j] = k / m
            jac[v + i, L.Y_STEM_VELOCITY + j] = c / m
            jac[L.Y_STEM_VELOCITY + i, p + j] = k / ms
            jac[L.Y_STEM_VELOCITY + i, v + j] = c / ms
            jac[L.Y_STEM_VELOCITY + i, L.Y_STEM_POSITION + j] = -k / ms
            jac[L.Y_STEM_VELOCITY + i, L.Y_STEM_VELOCITY + j] = -c / ms
    _add_contact_jacobian(y, omega, level, carried, model, jac, m)


@for_body(body_jacobian, "structure")
def _structure_jacobian(y, omega, level, carried, model, body, jac):
    """x'' = W y + H F_head(p, p') (+ load and gravity, constant here): the structure's W in the
    rows of x'', and H times the head force's derivatives."""
    n = y.shape[0]
    m = structure.modes(body)
    for i in range(n):
        for j in range(n):
            jac[i, j] = 0.0
    # dF_head/d(p, p') (3 x 6): the support damping, then the contact, unscaled, in the head's rows
    c_support = model[L.SUPPORT_DAMPING_N_S_M]
    p, v = L.Y_HEAD_POSITION, L.Y_HEAD_VELOCITY
    for i in range(L.N_HEAD_COORDINATES):
        jac[v + i, v + i] = -c_support
    _add_contact_jacobian(y, omega, level, carried, model, jac, 1.0)
    # its rows (x, y, z) over the head's entries of y (p, then p'), kept before W replaces them
    d = (jac[v, p], jac[v, p + 1], jac[v, p + 2], jac[v, v], jac[v, v + 1], jac[v, v + 2],
         jac[v + 1, p], jac[v + 1, p + 1], jac[v + 1, p + 2], jac[v + 1, v], jac[v + 1, v + 1], jac[v + 1, v + 2],
         jac[v + 2, p], jac[v + 2, p + 1], jac[v + 2, p + 2], jac[v + 2, v], jac[v + 2, v + 1], jac[v + 2, v + 2])
    for i in range(L.N_HEAD_COORDINATES):
        for j in range(L.N_Y_HEAD):
            jac[v + i, j] = 0.0
    for r in range(L.N_HEAD_COORDINATES + m):
        jac[position_entry(r, n), velocity_entry(r, n)] = 1.0
        row = velocity_entry(r, n)
        for c in range(n):
            jac[row, c] += body[r, c]
        for c in range(L.N_Y_HEAD):
            acc = 0.0
            for i in range(L.N_HEAD_COORDINATES):
                acc += body[r, n + L.STRUCTURE_HEAD_FORCE_COLUMN + i] * d[L.N_Y_HEAD * i + c]
            jac[row, c] += acc


@inline_kernel
def _delta(i, j):
    return 1.0 if i == j else 0.0


@inline_kernel
def _sliding_column(n, tau, kappa, dsn_dp, s_n, w, rb, rho, j):
    """Column j of rho dn/dp = P - kappa tau tau^T and of dv_t/dp, for v_t = v - s_n n + R_b w x n:
    (T_0j, T_1j, T_2j, D_0j, D_1j, D_2j) with D_mj = -(n_m ds_n/dp_j + s_n T_mj / rho) + R_b (w x T_:j)_m
    / rho. Straight-line code, three calls per Jacobian: a loop over (m, q) per entry, inlined nine
    times, cost the Jacobian's compile ~3 s (the products are summed in the order that loop did, so
    the results are those to the bit)."""
    t0 = (_delta(0, j) - n[0] * n[j]) - kappa * tau[0] * tau[j]
    t1 = (_delta(1, j) - n[1] * n[j]) - kappa * tau[1] * tau[j]
    t2 = (_delta(2, j) - n[2] * n[j]) - kappa * tau[2] * tau[j]
    d0 = -(n[0] * dsn_dp[j] + s_n * t0 / rho) + rb * (-w[2] * t1 + w[1] * t2) / rho
    d1 = -(n[1] * dsn_dp[j] + s_n * t1 / rho) + rb * (w[2] * t0 - w[0] * t2) / rho
    d2 = -(n[2] * dsn_dp[j] + s_n * t2 / rho) + rb * (-w[1] * t0 + w[0] * t1) / rho
    return t0, t1, t2, d0, d1, d2


@inline_kernel
def _zone(y, r, model):
    """The contact's geometry with its derivatives: (delta, n (3), K, rho, kappa, tau (3), dK/dp (3)).

    d delta/dp = n^T in both zones; dn/dp = (P - kappa tau tau^T) / rho with P = I - n n^T: on the
    seat rho = |p| and kappa = 0; on the edge rho = -|q - p| and kappa tau tau^T the turn of the
    nearest circle point q with p (tau the circle's tangent, kappa = rho_circle / |p_perp|)."""
    p = L.Y_HEAD_POSITION
    along, seat_depth, seated = seat_guard(y, r, model)
    if seated:
        return (seat_depth, y[p] / r, y[p + 1] / r, y[p + 2] / r, model[L.STIFFNESS_N_M15], r, 0.0,
                0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    return _edge_zone(y, r, along, model)


@kernel
def _edge_zone(y, r, along, model):
    """``_zone`` near the edge: a call, so that the Jacobian's seat path carries it only as a branch
    (inlined, this arithmetic costs the Jacobian's compile about a second)."""
    p = L.Y_HEAD_POSITION
    pole = L.CUP_POLE
    delta, nx, ny, nz, k, _, beta, u, k_edge, k_edge_slope, dist = edge_geometry(y, r, along, model)
    ax, ay, az = model[pole], model[pole + 1], model[pole + 2]
    rx, ry, rz, off = meridian(y, r, model)
    tx, ty, tz = ay * rz - az * ry, az * rx - ax * rz, ax * ry - ay * rx     # tau = a x rho-hat
    if along >= r * model[L.CAP_EDGE_COS]:
        nx, ny, nz = y[p] / r, y[p + 1] / r, y[p + 2] / r
        rho, kappa = r, 0.0
    else:
        rho, kappa = -dist, model[L.RIM_CIRCLE_M] * model[L.CAP_EDGE_SIN] / off
    if delta <= 0.0 or u >= 1.0:
        return delta, nx, ny, nz, k, rho, kappa, tx, ty, tz, 0.0, 0.0, 0.0
    # dK/dp = (K_seat - K_edge) s'(u) du/dp + (1 - s(u)) dK_edge/dbeta dbeta/dp, with
    # du/dp = -(R_c / a) dtheta/dp - u / (2 delta) n and dtheta/dp = -(a - cos(theta) p-hat) / (r sin(theta))
    cos_t = min(1.0, max(-1.0, along / r))
    sin_t = math.sqrt(1.0 - cos_t * cos_t)
    patch = math.sqrt(model[L.EFFECTIVE_RADIUS_M] * delta)
    across = (model[L.STIFFNESS_N_M15] - k_edge) * seat_share_slope(u)
    lean = model[L.CUP_RADIUS_M] / (patch * r * sin_t)
    half = 0.5 * u / delta
    dk0 = across * (lean * (ax - cos_t * y[p] / r) - half * nx)
    dk1 = across * (lean * (ay - cos_t * y[p + 1] / r) - half * ny)
    dk2 = across * (lean * (az - cos_t * y[p + 2] / r) - half * nz)
    if dist > 0.0:
        # dbeta/dp = -t / |q - p|, t = -(sin(beta) e + cos(beta) theta-hat), in the head's meridian
        ce, se = model[L.CAP_EDGE_COS], model[L.CAP_EDGE_SIN]
        sb, cb = math.sin(beta), math.cos(beta)
        turn = (1.0 - seat_share(u)) * k_edge_slope / dist
        dk0 += turn * (sb * (ce * ax + se * rx) + cb * (ce * rx - se * ax))
        dk1 += turn * (sb * (ce * ay + se * ry) + cb * (ce * ry - se * ay))
        dk2 += turn * (sb * (ce * az + se * rz) + cb * (ce * rz - se * az))
    return delta, nx, ny, nz, k, rho, kappa, tx, ty, tz, dk0, dk1, dk2


@inline_kernel
def _friction_derivatives(vt, model, level):
    """(u (3), mu, mu/|v_t|, mu') at the sliding velocity ``vt``, u = v_t/|v_t|: what the friction's
    derivative across and along the sliding direction is made of (at |v_t| = 0 the limit, an
    isotropic slope mu'(0) of the parabolic rise)."""
    speed = math.sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2])
    if speed > 0.0:
        mu = friction_coefficient(speed, model, level)
        return vt[0] / speed, vt[1] / speed, vt[2] / speed, mu, mu / speed, friction_slope(speed, model, level)
    slope = friction_slope(0.0, model, level)
    return 0.0, 0.0, 0.0, 0.0, slope, slope


@inline_kernel
def _add_rig_jacobian(y, model, jac, divisor):
    """The rig's spring's derivative, k_s RIG_DIRECTION RIG_DIRECTION^T (its slope), in the head's rows."""
    p, vel = L.Y_HEAD_POSITION, L.Y_HEAD_VELOCITY
    _, slope = rig_force(y, model)
    for i in range(3):
        for j in range(3):
            jac[vel + i, p + j] += slope * model[L.RIG_DIRECTION + i] * model[L.RIG_DIRECTION + j] / divisor


@kernel
def _add_contact_jacobian(y, omega, level, carried, model, jac, divisor):
    """Add the contact's derivative (normal force and friction, divided by ``divisor``: the
    head's mass, or 1 for the force itself) and the rig's spring's to the head's acceleration rows
    of ``jac``. Scalar loops only: the integrator calls this every step, so it allocates nothing
    (3x3 blocks are computed entry by entry)."""
    p, vel = L.Y_HEAD_POSITION, L.Y_HEAD_VELOCITY
    if model[L.RIG_ON] != 0.0:
        _add_rig_jacobian(y, model, jac, divisor)
    r = head_distance(y)
    if r == 0.0:
        return
    delta, n0, n1, n2, k, rho, kappa, t0, t1, t2, dk0, dk1, dk2 = _zone(y, r, model)
    if delta <= 0.0:
        return
    n = (n0, n1, n2)
    tau = (t0, t1, t2)
    dk = (dk0, dk1, dk2)
    v = (y[vel], y[vel + 1], y[vel + 2])
    w = (omega[0], omega[1], omega[2])
    s_n = v[0] * n[0] + v[1] * n[1] + v[2] * n[2]
    s_tau = kappa * (v[0] * tau[0] + v[1] * tau[1] + v[2] * tau[2])
    damped = 1.0 if model[L.CONTACT_LAW] == L.CONTACT_HERTZ else 1.0 + dissipation(s_n, carried, model)
    fn = k * delta ** 1.5 * damped
    if fn <= 0.0:
        return
    rb = model[L.HEAD_RADIUS_M]
    dfn_ddelta = 1.5 * k * math.sqrt(delta) * damped
    dfn_dsn = damping_coefficient(k * delta ** 1.5, carried, model)
    dfn_dk = delta ** 1.5 * damped
    # ds_n/dp = (dn/dp)^T v = (P v - kappa (tau . v) tau) / rho
    dsn_dp = ((v[0] - s_n * n[0] - s_tau * tau[0]) / rho, (v[1] - s_n * n[1] - s_tau * tau[1]) / rho,
              (v[2] - s_n * n[2] - s_tau * tau[2]) / rho)
    dfn_dp = (dfn_ddelta * n[0] + dfn_dsn * dsn_dp[0] + dfn_dk * dk[0],
              dfn_ddelta * n[1] + dfn_dsn * dsn_dp[1] + dfn_dk * dk[1],
              dfn_ddelta * n[2] + dfn_dsn * dsn_dp[2] + dfn_dk * dk[2])
    # sliding velocity v_t = P v + R_b Omega x n, and friction -F_n G(v_t), G(w) = mu(|w|) w/|w|
    vt = (v[0] - s_n * n[0] + rb * (w[1] * n[2] - w[2] * n[1]),
          v[1] - s_n * n[1] + rb * (w[2] * n[0] - w[0] * n[2]),
          v[2] - s_n * n[2] + rb * (w[0] * n[1] - w[1] * n[0]))
    u0, u1, u2, mu, across, along = _friction_derivatives(vt, model, level)
    u = (u0, u1, u2)
    # rho dn/dp and dv_t/dp (m, j), the same for every row i of the friction's derivative: once, row-major
    t00, t10, t20, d00, d10, d20 = _sliding_column(n, tau, kappa, dsn_dp, s_n, w, rb, rho, 0)
    t01, t11, t21, d01, d11, d21 = _sliding_column(n, tau, kappa, dsn_dp, s_n, w, rb, rho, 1)
    t02, t12, t22, d02, d12, d22 = _sliding_column(n, tau, kappa, dsn_dp, s_n, w, rb, rho, 2)
    turn = (t00, t01, t02, t10, t11, t12, t20, t21, t22)
    dvt_dp = (d00, d01, d02, d10, d11, d12, d20, d21, d22)
    for i in range(3):
        g_i = mu * u[i]
        for j in range(3):
            d_normal_dp = -(n[i] * dfn_dp[j] + fn * turn[3 * i + j] / rho)
            d_normal_dv = -n[i] * dfn_dsn * n[j]
            # dG/dw (i, m) times dv_t/dp (m, j) and dv_t/dv (m, j) = P (m, j)
            slide_p = 0.0
            slide_v = 0.0
            for m in range(3):
                dg = across * (_delta(i, m) - u[i] * u[m]) + along * u[i] * u[m]
                slide_p += dg * dvt_dp[3 * m + j]
                slide_v += dg * (_delta(m, j) - n[m] * n[j])
            d_friction_dp = -(g_i * dfn_dp[j] + fn * slide_p)
            d_friction_dv = -(g_i * dfn_dsn * n[j] + fn * slide_v)
            jac[vel + i, p + j] += (d_normal_dp + d_friction_dp) / divisor
            jac[vel + i, vel + j] += (d_normal_dv + d_friction_dv) / divisor
