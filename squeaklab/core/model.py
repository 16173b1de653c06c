"""Forces on the femoral head inside the cup: pure compiled functions on arrays.

Equation numbers refer to Askari et al. 2014 (docs/model.md gives the reference and says
where we depart from it). Everything is in SI units in the pelvis (cup) frame.
"""
from __future__ import annotations

import math

import numpy as np

from . import layout as L
from . import structure
from .jit import allocating_kernel, body_operation, for_body, inline_kernel, kernel
from .forcing import eval_forcing_and_level, eval_forcing_rate
from .contact import geometry, rim_table
from .statemap import position_entry, velocity_entry


@inline_kernel
def friction_peak(model, level):
    """The coefficient a law rises to over |v_t| < v0: c_f for Stribeck, c_d for Coulomb, the film's
    level mu(t) for the lubricated law (``level``, ignored by the others)."""
    law = model[L.FRICTION_LAW]
    if law == L.FRICTION_STRIBECK:
        return model[L.MU_STATIC]
    if law == L.FRICTION_LUBRICATED:
        return level
    return model[L.MU_DYNAMIC]


@inline_kernel
def friction_coefficient(speed_m_s, model, level):
    """mu(|v_t|) >= 0 for the friction law in ``model`` (eq. 22 for Stribeck; ``level``: the
    lubricated law's mu(t) at the instant).

    Every law rises parabolically from 0 to its peak over ``|v| < v0`` so that the force is
    continuous through zero sliding speed; Coulomb and the lubricated law then stay there.
    """
    law = model[L.FRICTION_LAW]
    if law == L.FRICTION_NONE:
        return 0.0
    v0 = model[L.V0_M_S]
    peak = friction_peak(model, level)
    if speed_m_s < v0:
        u = speed_m_s - v0
        return peak - peak * u * u / (v0 * v0)
    if law != L.FRICTION_STRIBECK:
        return peak
    mu_d = model[L.MU_DYNAMIC]
    return mu_d + (peak - mu_d) * math.exp(-model[L.XI_S_M] * (speed_m_s - v0))


@inline_kernel
def friction_slope(speed_m_s, model, level):
    """d mu / d|v_t| (s/m): positive on the parabolic rise, the negative Stribeck slope
    above v0 (the source of negative damping), zero for Coulomb and lubricated sliding."""
    law = model[L.FRICTION_LAW]
    if law == L.FRICTION_NONE:
        return 0.0
    v0 = model[L.V0_M_S]
    peak = friction_peak(model, level)
    if speed_m_s < v0:
        return -2.0 * peak * (speed_m_s - v0) / (v0 * v0)
    if law != L.FRICTION_STRIBECK:
        return 0.0
    xi = model[L.XI_S_M]
    return -xi * (peak - model[L.MU_DYNAMIC]) * math.exp(-xi * (speed_m_s - v0))


@inline_kernel
def hysteresis_factor(model):
    """h in F_n = K delta^1.5 (1 + h delta_dot / delta_dot(-)) for an impact law (Lankarani-
    Nikravesh or Flores: the restitution c_e holds at the contact's own delta-dot(-))."""
    e = model[L.RESTITUTION]
    if model[L.CONTACT_LAW] == L.CONTACT_LANKARANI_NIKRAVESH:
        return 0.75 * (1.0 - e * e)
    return 8.0 * (1.0 - e) / (5.0 * e)   # Flores et al. 2011, valid for any restitution


@inline_kernel
def dissipation(penetration_rate_m_s, impact_velocity_m_s, model):
    """The dissipative factor's part D in F_n = K delta^1.5 (1 + D): 1.5 alpha delta_dot for
    Hunt-Crossley (alpha a constant of the materials: the same damping however the contact
    began), h delta_dot / delta_dot(-) for the impact laws."""
    if model[L.CONTACT_LAW] == L.CONTACT_HUNT_CROSSLEY:
        return 1.5 * model[L.CONTACT_DAMPING_S_M] * penetration_rate_m_s
    return hysteresis_factor(model) * penetration_rate_m_s / impact_velocity_m_s


@inline_kernel
def damping_coefficient(elastic_N, impact_velocity_m_s, model):
    """d F_n / d delta_dot (N s/m) where the elastic force is ``elastic_N`` (K delta^1.5): 0 for
    Hertz, 1.5 alpha K delta^1.5 for Hunt-Crossley, h K delta^1.5 / delta_dot(-) for the impact laws."""
    law = model[L.CONTACT_LAW]
    if law == L.CONTACT_HERTZ:
        return 0.0
    if law == L.CONTACT_HUNT_CROSSLEY:
        return elastic_N * (1.5 * model[L.CONTACT_DAMPING_S_M])
    return elastic_N * hysteresis_factor(model) / impact_velocity_m_s


@inline_kernel
def normal_force(stiffness, penetration_m, penetration_rate_m_s, impact_velocity_m_s, model):
    """Normal contact force magnitude F_n >= 0 (eqs. 16-18 and the Hunt-Crossley/Flores
    variants) with K = ``stiffness`` (the zone's, ``contact.geometry``). ``impact_velocity_m_s`` is
    delta-dot at the start of this contact (unused by Hertz and Hunt-Crossley)."""
    if penetration_m <= 0.0:
        return 0.0
    elastic = stiffness * penetration_m * math.sqrt(penetration_m)
    if model[L.CONTACT_LAW] == L.CONTACT_HERTZ:
        return elastic
    force = elastic * (1.0 + dissipation(penetration_rate_m_s, impact_velocity_m_s, model))
    return force if force > 0.0 else 0.0  # a dissipative law must not pull the bodies together


# --- what depends on the body behind the head: a rigid stem (None), the compliant stem's array,
# or a structure's packed 2-D array (jit.body_operation resolves each from the type of ``body``) -------------

@body_operation
def state_size(body):
    """Entries of the model's state y: 6 (the head), 12 (head and stem body) or 6 + 2 m (head and a
    structure's m modal coordinates); a constant of each compiled version but the structure's."""


@for_body(state_size, "rigid")
def _rigid_state_size(body):
    return L.N_Y_RIGID


@for_body(state_size, "compliant")
def _compliant_state_size(body):
    return L.N_Y_COMPLIANT


@for_body(state_size, "structure")
def _structure_state_size(body):
    return L.N_Y_HEAD + 2 * structure.modes(body)


@body_operation
def couple_body(y, model, body, ev):
    """Turn the rigid-stem record ``ev`` that ``evaluate`` wrote into the body's."""


@for_body(couple_body, "rigid")
def _rigid_coupling(y, model, body, ev):
    return None


@for_body(couple_body, "compliant")
def _compliant_coupling(y, model, body, ev):
    """The load acts on the stem body, and the head is driven by the stem's spring-damper
    S = K_s (x_s - p) + C_s (v_s - v) instead, so its acceleration changes by (S - F) / m_h.

    The stem body's position x_s is where the head center would sit with the spring
    unstretched: the spring carries the load when x_s - p = K_s^-1 (F - m_s g)."""
    k = L.STEM_STIFFNESS_N_M
    c = L.STEM_DAMPING_N_S_M
    p, v = L.Y_HEAD_POSITION, L.Y_HEAD_VELOCITY
    ex = y[L.Y_STEM_POSITION] - y[p]
    ey = y[L.Y_STEM_POSITION + 1] - y[p + 1]
    ez = y[L.Y_STEM_POSITION + 2] - y[p + 2]
    ux = y[L.Y_STEM_VELOCITY] - y[v]
    uy = y[L.Y_STEM_VELOCITY + 1] - y[v + 1]
    uz = y[L.Y_STEM_VELOCITY + 2] - y[v + 2]
    inv_m = 1.0 / model[L.MASS_KG]
    inv_ms = 1.0 / body[L.STEM_MASS_KG]
    for i in range(3):
        row = 3 * i
        spring = (body[k + row] * ex + body[k + row + 1] * ey + body[k + row + 2] * ez
                  + body[c + row] * ux + body[c + row + 1] * uy + body[c + row + 2] * uz)
        load = ev[L.EV_LOAD + i]
        ev[L.EV_ACCELERATION + i] += (spring - load) * inv_m
        ev[L.EV_STEM_ACCELERATION + i] = (load - spring) * inv_ms
    ev[L.EV_STEM_ACCELERATION + 2] -= model[L.GRAVITY_M_S2]


@for_body(couple_body, "structure")
def _structure_coupling(y, model, body, ev):
    """The head is a node of the structure: the force on it (contact, friction, support damping;
    recorded as EV_HEAD_FORCE) is an input of the structure's equations, and the load acts where
    the structure says; the head's acceleration is the structure's p''."""
    damping = model[L.SUPPORT_DAMPING_N_S_M]
    fn = ev[L.EV_NORMAL_FORCE]
    for i in range(3):
        ev[L.EV_HEAD_FORCE + i] = -fn * ev[L.EV_NORMAL + i] + ev[L.EV_FRICTION + i] - damping * y[L.Y_HEAD_VELOCITY + i]
    if model[L.RIG_ON] != 0.0:
        for i in range(3):
            ev[L.EV_HEAD_FORCE + i] += ev[L.EV_RIG_FORCE + i]
    load = ev[L.EV_LOAD:L.EV_LOAD + 3]
    force = ev[L.EV_HEAD_FORCE:L.EV_HEAD_FORCE + 3]
    for i in range(3):
        ev[L.EV_ACCELERATION + i] = structure.acceleration(i, y, load, force, body)


@body_operation
def body_derivative(y, ev, body, dydt):
    """The body's entries of dy/dt (after the head's six)."""


@for_body(body_derivative, "rigid")
def _rigid_derivative(y, ev, body, dydt):
    return None


@for_body(body_derivative, "compliant")
def _compliant_derivative(y, ev, body, dydt):
    for i in range(3):
        dydt[L.Y_STEM_POSITION + i] = y[L.Y_STEM_VELOCITY + i]
        dydt[L.Y_STEM_VELOCITY + i] = ev[L.EV_STEM_ACCELERATION + i]


@for_body(body_derivative, "structure")
def _structure_derivative(y, ev, body, dydt):
    n = y.shape[0]
    load = ev[L.EV_LOAD:L.EV_LOAD + 3]
    force = ev[L.EV_HEAD_FORCE:L.EV_HEAD_FORCE + 3]
    for r in range(L.N_HEAD_COORDINATES, n // 2):     # the modal coordinates: x'' rows after the head's
        dydt[position_entry(r, n)] = y[velocity_entry(r, n)]
        dydt[velocity_entry(r, n)] = structure.acceleration(r, y, load, force, body)


@body_operation
def body_outputs(y, ev, body, row):
    """The output row's body entries: position and velocity (OUT_STEM_*) and acceleration
    (EV_STEM_ACCELERATION of the row's record); zero with a rigid stem."""


@for_body(body_outputs, "rigid")
def _rigid_outputs(y, ev, body, row):
    for i in range(3):
        row[L.OUT_STEM_POSITION + i] = 0.0
        row[L.OUT_STEM_VELOCITY + i] = 0.0
        ev[L.EV_STEM_ACCELERATION + i] = 0.0


@for_body(body_outputs, "compliant")
def _compliant_outputs(y, ev, body, row):
    for i in range(3):
        row[L.OUT_STEM_POSITION + i] = y[L.Y_STEM_POSITION + i]
        row[L.OUT_STEM_VELOCITY + i] = y[L.Y_STEM_VELOCITY + i]


@for_body(body_outputs, "structure")
def _structure_outputs(y, ev, body, row):
    load = ev[L.EV_LOAD:L.EV_LOAD + 3]
    force = ev[L.EV_HEAD_FORCE:L.EV_HEAD_FORCE + 3]
    for i in range(3):
        row[L.OUT_STEM_POSITION + i] = structure.output_displacement(i, y, body)
        row[L.OUT_STEM_VELOCITY + i] = structure.output_velocity(i, y, body)
        ev[L.EV_STEM_ACCELERATION + i] = structure.output_acceleration(i, y, load, force, body)


@body_operation
def body_response(model, body):
    """(the head's acceleration per newton on it, 1/kg; the body's damping of the head's velocity,
    1/s): what ``velocity_rate`` scales the contact's rates by and adds."""


@for_body(body_response, "rigid")
def _rigid_response(model, body):
    return 1.0 / model[L.MASS_KG], 0.0


@for_body(body_response, "compliant")
def _compliant_response(model, body):
    row = 0.0
    for i in range(3):
        k = L.STEM_DAMPING_N_S_M + 3 * i
        row = max(row, abs(body[k]) + abs(body[k + 1]) + abs(body[k + 2]))
    return 1.0 / model[L.MASS_KG], row / model[L.MASS_KG]


@for_body(body_response, "structure")
def _structure_response(model, body):
    return structure.head_inverse_mass(body), structure.velocity_rate(body)


@kernel
def velocity_rate(ev, carried, model, body):
    """How fast the head's velocity reacts to itself, 1/s, from its evaluation record: the
    contact's dissipation, the support damping and friction's sensitivity to the sliding velocity
    (F_n max(|mu'|, mu/|v_t|)), over the head's mass, and the body's damping. It is the size of
    the state equation's largest real (stiff) eigenvalues: friction's slope in stick makes it
    ~1e8 1/s, where an explicit step is stable only below ~3.7/rate."""
    rate = model[L.SUPPORT_DAMPING_N_S_M]
    fn = ev[L.EV_NORMAL_FORCE]
    if fn > 0.0:
        depth = ev[L.EV_PENETRATION]
        rate += damping_coefficient(ev[L.EV_CONTACT_STIFFNESS] * depth * math.sqrt(depth), carried, model)
        vx, vy, vz = ev[L.EV_SLIDING_VELOCITY], ev[L.EV_SLIDING_VELOCITY + 1], ev[L.EV_SLIDING_VELOCITY + 2]
        speed = math.sqrt(vx * vx + vy * vy + vz * vz)
        level = ev[L.EV_FRICTION_LEVEL]
        slope = abs(friction_slope(speed, model, level))
        across = friction_coefficient(speed, model, level) / speed if speed > 0.0 else slope
        rate += fn * max(slope, across)
    inverse_mass, body_rate = body_response(model, body)
    return rate * inverse_mass + body_rate


@inline_kernel
def state_derivative(y, ev, body, dydt):
    """dy/dt from the state and its evaluation record: velocities, then accelerations."""
    for i in range(L.N_HEAD_COORDINATES):
        dydt[L.Y_HEAD_POSITION + i] = y[L.Y_HEAD_VELOCITY + i]
        dydt[L.Y_HEAD_VELOCITY + i] = ev[L.EV_ACCELERATION + i]
    body_derivative(y, ev, body, dydt)


@inline_kernel
def rhs(t, y, carried, problem, ev, dydt):
    """f(t, y) into ``dydt``, with the evaluation record there into ``ev``: the model's one
    right-hand side, as every method and the loop call it (``carried``: what the contact
    carries, ``contact.begin``)."""
    evaluate(t, y, carried, problem, ev)
    state_derivative(y, ev, problem.body, dydt)


@inline_kernel
def evaluate(t, y, carried, problem, ev):
    """Evaluate the model of ``problem`` (``core.problem.Problem``) at state ``y`` (layout.Y_*:
    the head's p and p_dot, then the body's), writing the record ``ev`` (layout.EV_*).

    The call passes the four arrays the model needs, not the whole bundle: each array is seven
    machine words, and the model is evaluated six times an RKF45 step."""
    evaluate_model(t, y, carried, problem.model, problem.body, problem.table, problem.knots_per_s, ev)


@kernel
def evaluate_model(t, y, carried, model, body, table, knots_per_s, ev):
    """``evaluate`` on the model's arrays.

    ``body`` is None for a rigid stem (the stem entries of ``ev`` are then left as they are),
    the compliant stem's array (layout.STEM_*) or a structure's packed 2-D array
    (``structure``). numba compiles one version for each, with only that body's code
    (``couple_body``), so the rigid loop runs on fixed-size (6-entry) loops with no branch on the
    model: either costs it 25-35 %."""
    # load (3) and omega (3), contiguous in ev; the film's friction level, tabulated with the gait
    level = eval_forcing_and_level(t, table, knots_per_s, ev, L.EV_LOAD, model)
    v = L.Y_HEAD_VELOCITY
    vx, vy, vz = y[v], y[v + 1], y[v + 2]
    # the zone's depth, normal and stiffness (exactly centered: n = 0, no contact)
    penetration, nx, ny, nz, stiffness, edge_share, beta = geometry(y, model)
    penetration_rate = vx * nx + vy * ny + vz * nz
    fn = normal_force(stiffness, penetration, penetration_rate, carried, model)   # carried: the contact's delta-dot(-)

    # eq. 8: sliding velocity of the head's contact point over the cup
    wx, wy, wz = ev[L.EV_OMEGA], ev[L.EV_OMEGA + 1], ev[L.EV_OMEGA + 2]
    rb = model[L.HEAD_RADIUS_M]
    vtx = vx - penetration_rate * nx + rb * (wy * nz - wz * ny)
    vty = vy - penetration_rate * ny + rb * (wz * nx - wx * nz)
    vtz = vz - penetration_rate * nz + rb * (wx * ny - wy * nx)
    speed = math.sqrt(vtx * vtx + vty * vty + vtz * vtz)

    fx = fy = fz = 0.0
    if fn > 0.0 and speed > 0.0:
        mu = friction_coefficient(speed, model, level)
        scale = -mu * fn / speed  # eq. 21: a follower force opposing the sliding
        fx, fy, fz = scale * vtx, scale * vty, scale * vtz

    # support damping (our extension; 0 = the paper's model): the body, bone and soft tissue
    # dissipate the head's motion relative to the cup
    damping = model[L.SUPPORT_DAMPING_N_S_M]
    inv_m = 1.0 / model[L.MASS_KG]
    ev[L.EV_ACCELERATION] = (ev[L.EV_LOAD] - fn * nx + fx - damping * vx) * inv_m
    ev[L.EV_ACCELERATION + 1] = (ev[L.EV_LOAD + 1] - fn * ny + fy - damping * vy) * inv_m
    ev[L.EV_ACCELERATION + 2] = ((ev[L.EV_LOAD + 2] - fn * nz + fz - damping * vz) * inv_m
                                 - model[L.GRAVITY_M_S2])
    ev[L.EV_NORMAL_FORCE] = fn
    ev[L.EV_FRICTION] = fx
    ev[L.EV_FRICTION + 1] = fy
    ev[L.EV_FRICTION + 2] = fz
    ev[L.EV_SLIDING_VELOCITY] = vtx
    ev[L.EV_SLIDING_VELOCITY + 1] = vty
    ev[L.EV_SLIDING_VELOCITY + 2] = vtz
    ev[L.EV_NORMAL] = nx
    ev[L.EV_NORMAL + 1] = ny
    ev[L.EV_NORMAL + 2] = nz
    ev[L.EV_PENETRATION] = penetration
    ev[L.EV_PENETRATION_RATE] = penetration_rate
    ev[L.EV_FRICTION_LEVEL] = level
    ev[L.EV_CONTACT_STIFFNESS] = stiffness
    ev[L.EV_EDGE_SHARE] = edge_share
    ev[L.EV_RIM_ANGLE] = beta
    if model[L.RIG_ON] != 0.0:    # EV_RIG_FORCE is only written, and read, with the rig on
        spring, _ = rig_force(y, model)
        for i in range(3):
            ev[L.EV_RIG_FORCE + i] = spring * model[L.RIG_DIRECTION + i]
            ev[L.EV_ACCELERATION + i] += spring * model[L.RIG_DIRECTION + i] * inv_m
    couple_body(y, model, body, ev)


@inline_kernel
def rig_force(y, model):
    """The rig's medial-lateral spring (ISO 14242-4 microseparation), as (its force on the head
    along RIG_DIRECTION, N; its derivative along it, N/m): F_pre + k (d - s) for the head's lateral
    displacement s and the mismatch d, and 0 once the spring is fully extended (it only pushes)."""
    p = L.Y_HEAD_POSITION
    d = L.RIG_DIRECTION
    s = y[p] * model[d] + y[p + 1] * model[d + 1] + y[p + 2] * model[d + 2]
    force = model[L.RIG_PRELOAD_N] + model[L.RIG_STIFFNESS_N_M] * (model[L.RIG_MISMATCH_M] - s)
    if force <= 0.0:
        return 0.0, 0.0
    return force, -model[L.RIG_STIFFNESS_N_M]


@kernel
def write_sample(t, y, carried, problem, row):
    """Fill one output row (layout.OUT_*): state, model record, moment and Hertz stress."""
    for i in range(L.N_HEAD_COORDINATES):
        row[L.OUT_POSITION + i] = y[L.Y_HEAD_POSITION + i]
        row[L.OUT_VELOCITY + i] = y[L.Y_HEAD_VELOCITY + i]
    ev = row[L.OUT_EV:L.OUT_EV + L.N_EV]
    evaluate(t, y, carried, problem, ev)
    body_outputs(y, ev, problem.body, row)
    model = problem.model

    # eq. 25, as the moment the femur supplies: I * d(omega)/dt minus the friction moment
    # about the head center (R_b n x F_friction, friction acting on the head).
    m = row[L.OUT_MOMENT:L.OUT_MOMENT + 3]
    eval_forcing_rate(t, problem.table, problem.knots_per_s, L.FORCING_OMEGA, m, 0, 3)
    rb = model[L.HEAD_RADIUS_M]
    inertia = model[L.INERTIA_KG_M2]
    nx, ny, nz = ev[L.EV_NORMAL], ev[L.EV_NORMAL + 1], ev[L.EV_NORMAL + 2]
    fx, fy, fz = ev[L.EV_FRICTION], ev[L.EV_FRICTION + 1], ev[L.EV_FRICTION + 2]
    m[0] = inertia * m[0] - rb * (ny * fz - nz * fy)
    m[1] = inertia * m[1] - rb * (nz * fx - nx * fz)
    m[2] = inertia * m[2] - rb * (nx * fy - ny * fx)

    fn = ev[L.EV_NORMAL_FORCE]
    share = ev[L.EV_EDGE_SHARE]
    row[L.OUT_EDGE_PRESSURE] = 0.0
    if fn > 0.0:
        # the seat's circular patch under its share of F_n; the edge's elliptical one under the rest
        seat = fn * (1.0 - share)
        a = (0.75 * seat * model[L.EFFECTIVE_RADIUS_M] / model[L.EFFECTIVE_MODULUS_PA]) ** (1.0 / 3.0)
        row[L.OUT_CONTACT_RADIUS] = a
        row[L.OUT_CONTACT_PRESSURE] = 1.5 * seat / (math.pi * a * a) if seat > 0.0 else 0.0
        if share > 0.0:
            edge = fn * share
            semi_axes, _ = rim_table(model, L.RIM_PATCH_TABLE, ev[L.EV_RIM_ANGLE])
            row[L.OUT_EDGE_PRESSURE] = 1.5 * edge / (math.pi * semi_axes * edge ** (2.0 / 3.0))
            row[L.OUT_CONTACT_PRESSURE] = max(row[L.OUT_CONTACT_PRESSURE], row[L.OUT_EDGE_PRESSURE])
    else:
        row[L.OUT_CONTACT_RADIUS] = 0.0
        row[L.OUT_CONTACT_PRESSURE] = 0.0
    row[L.OUT_IMPACT_VELOCITY] = carried


@allocating_kernel
def derivative(t, y, carried, problem, dydt):
    """f(t, y) of the state equation (eq. 31), for cross-checks against other solvers."""
    rhs(t, y, carried, problem, np.empty(L.N_EV), dydt)
