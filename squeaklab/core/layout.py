"""Index layouts of the flat arrays the compiled core works on, and the one home of its codes.

The core takes plain float64 arrays so it can be compiled and cached; these integer
constants name their slots. numba folds module-level integers into compile-time constants.
This module imports nothing, so the friendly layer can read the codes without loading numba.
"""

# --- model parameter vector (``model``) -------------------------------------------------
MASS_KG = 0
HEAD_RADIUS_M = 1
CLEARANCE_M = 2
STIFFNESS_N_M15 = 3          # K of eq. 19, N/m^1.5
CONTACT_LAW = 4              # one of the CONTACT_* codes
RESTITUTION = 5
IMPACT_VELOCITY_FLOOR_M_S = 6
FRICTION_LAW = 7             # one of the FRICTION_* codes
MU_STATIC = 8
MU_DYNAMIC = 9
V0_M_S = 10
XI_S_M = 11
GRAVITY_M_S2 = 12            # along -z of the pelvis frame
INERTIA_KG_M2 = 13
EFFECTIVE_RADIUS_M = 14      # R* = R_b R_c / (R_c - R_b) for the Hertz patch
EFFECTIVE_MODULUS_PA = 15    # E* with 1/E* = sigma_b + sigma_c
SUPPORT_DAMPING_N_S_M = 16   # viscous support on the head center's velocity (our extension)
CONTACT_DAMPING_S_M = 17     # Hunt-Crossley's alpha: F_n = K delta^1.5 (1 + 1.5 alpha delta-dot), a material constant
# the liner's rim (core.contact): a spherical cap of half-angle theta_e about the pole a, ending in a
# convex edge (a torus of tube radius r_e whose centre circle lies R_c + r_e from the cup centre)
CUP_POLE = 18                # 3: unit vector a from the cup centre to its pole
CAP_EDGE_COS = 21            # cos theta_e (theta_e = half the coverage angle)
CAP_EDGE_SIN = 22            # sin theta_e
CAP_EDGE_ANGLE = 23          # theta_e, rad
CUP_RADIUS_M = 24            # R_c = R_b + c
RIM_RADIUS_M = 25            # r_e, the edge's radius
RIM_CIRCLE_M = 26            # R_c + r_e: the edge's centre circle from the cup centre
SEAT_GUARD_COS = 27          # cos(theta_e - guard): nearer the pole, and not deeper than
SEAT_GUARD_DEPTH_M = 28      #   this, the seat's patch cannot reach the edge (the fast path)
RIM_ANGLE_STEP = 29          # the rim tables' knot spacing in beta, rad (knots at 0, step, ..., theta_e)
# the rig's medial-lateral spring (ISO 14242-4 microseparation; off when RIG_ON is 0)
RIG_ON = 30
RIG_DIRECTION = 31           # 3: the lateral unit vector the spring pushes the head along
RIG_STIFFNESS_N_M = 34
RIG_PRELOAD_N = 35           # the spring's force when the head sits at the mismatch
RIG_MISMATCH_M = 36
N_RIM_KNOTS = 65
RIM_STIFFNESS_TABLE = 37     # N_RIM_KNOTS values K_rim(beta), N/m^1.5, then their slopes dK/dbeta
RIM_PATCH_TABLE = RIM_STIFFNESS_TABLE + 2 * N_RIM_KNOTS   # the same for a b / F^(2/3), m^2/N^(2/3)
N_MODEL = RIM_PATCH_TABLE + 2 * N_RIM_KNOTS

CONTACT_HERTZ = 0
CONTACT_LANKARANI_NIKRAVESH = 1
CONTACT_HUNT_CROSSLEY = 2
CONTACT_FLORES = 3
CONTACT_CODES = {"hunt-crossley": CONTACT_HUNT_CROSSLEY, "lankarani-nikravesh": CONTACT_LANKARANI_NIKRAVESH,
                 "hertz": CONTACT_HERTZ, "flores": CONTACT_FLORES}
# the laws whose dissipation is set per contact by its delta-dot(-) (an impact's restitution)
IMPACT_CONTACT_MODELS = ("lankarani-nikravesh", "flores")

FRICTION_NONE = 0
FRICTION_COULOMB = 1
FRICTION_STRIBECK = 2
FRICTION_LUBRICATED = 3      # Coulomb at the level the film sets over the gait (forcing channel FORCING_FRICTION)
FRICTION_CODES = {"stribeck": FRICTION_STRIBECK, "coulomb": FRICTION_COULOMB,
                  "none": FRICTION_NONE, "lubricated": FRICTION_LUBRICATED}

# --- compliant stem vector (the core's ``body``; ``None`` stands for a rigid stem, a 2-D array
# for a structure) ------------------------------------------------------------------------------
# A separate argument, not part of ``model``: numba compiles the integrator once per body
# (its type), and the body's code is chosen by that type (jit.body_operation).
STEM_MASS_KG = 0
STEM_STIFFNESS_N_M = 1       # 3x3, row-major, cup frame: K_s = m_s sum_i omega_i^2 a_i a_i^T
STEM_DAMPING_N_S_M = 10      # 3x3, row-major: C_s = 2 zeta m_s sum_i omega_i a_i a_i^T
STEM_COMPLIANCE_M_N = 19     # 3x3, row-major: K_s^-1
N_STEM = 28

# --- forcing table channels (load in the cup frame, then head angular velocity) ---------
FORCING_LOAD = 0             # 3 channels, N
FORCING_OMEGA = 3            # 3 channels, rad/s
N_FORCING = 6                # what every run's table holds
FORCING_FRICTION = 6         # with friction.law = "lubricated": the friction level mu(t) the film sets

# --- the model's state y ----------------------------------------------------------------------
# The head's position (m) and velocity (m/s) first, then the body's q positions and their q
# rates (a compliant stem: the stem body's position and velocity, q = 3; a structure: its m
# modal coordinates and their rates, q = m). The head always comes first, so everything that
# only needs the head reads y[:6] whatever the model. The functions below are the one map of
# this layout: the compiled core uses them (``core.statemap``), and so does the friendly layer.
N_HEAD_COORDINATES = 3       # the head centre's x, y, z: y holds their positions, then their rates
Y_HEAD_POSITION = 0
Y_HEAD_VELOCITY = N_HEAD_COORDINATES
N_Y_HEAD = 2 * N_HEAD_COORDINATES   # the head's entries; a body's follow
Y_STEM_POSITION = 6
Y_STEM_VELOCITY = 9
N_Y_RIGID = N_Y_HEAD
N_Y_COMPLIANT = 12


def position_entry(i, n):
    """Where the i-th of the n/2 positions (the head's three, then the body's) sits in y."""
    return i if i < N_HEAD_COORDINATES else N_HEAD_COORDINATES + i


def velocity_entry(i, n):
    """Where the i-th velocity (the rate of ``position_entry(i, n)``) sits in y."""
    if i < N_HEAD_COORDINATES:
        return N_HEAD_COORDINATES + i
    return N_HEAD_COORDINATES + (n - N_Y_HEAD) // 2 + i


def is_position(i, n):
    """Whether entry i of an n-entry state y is a position."""
    return i < N_HEAD_COORDINATES or N_Y_HEAD <= i < N_Y_HEAD + (n - N_Y_HEAD) // 2


def state_entries(n):
    """(positions, velocities): the entries of y that hold the positions and their rates, in
    matching order (lists of n/2 indices)."""
    return ([position_entry(i, n) for i in range(n // 2)], [velocity_entry(i, n) for i in range(n // 2)])

# --- a structure (``body`` a square 2-D array of 13 + 2 m rows and columns; core.structure) -------
# columns: y's n = 6 + 2 m, then these (offsets after n):
STRUCTURE_LOAD_COLUMN = 0          # 3: the gait load's
STRUCTURE_HEAD_FORCE_COLUMN = 3    # 3: the force on the head's
STRUCTURE_CONSTANT_COLUMN = 6      # 1: gravity's
# rows: the 3 + m rows of x'' first, then these (offsets after m):
STRUCTURE_OUT_ACCEL_ROW = 3        # 3: the output node's acceleration
STRUCTURE_OUT_DISPLACEMENT_ROW = 6  # 3: its displacement
STRUCTURE_HEAD_ROW = 9             # 3: the load the contact carries at rest
STRUCTURE_STATIC_ROW = 12          # m: eta at rest; then one row of scalars (12 + 2 m)
# in the HEAD rows and the STATIC rows (from column 0: the load's 3 first)
STRUCTURE_HEAD_GRAVITY_COLUMN = 3
STRUCTURE_HEAD_STIFFNESS_COLUMN = 4
STRUCTURE_STATIC_GRAVITY_COLUMN = 3
STRUCTURE_FIXED_SIZE = 13          # the array is STRUCTURE_FIXED_SIZE + 2 m square

# --- integrator state vector (``state``) -------------------------------------------------
STATE_T = 0
STATE_H = 1                  # next trial step, s
STATE_IMPACT_VELOCITY = 2    # what the contact carries (contact.begin): delta-dot at its start, m/s
STATE_Y = 3                  # the model's y, all n entries of it: the vector is STATE_Y + n long

# --- integrator counters (``counters``, int64) --------------------------------------------
COUNT_ACCEPTED = 0
COUNT_REJECTED = 1
COUNT_NEXT_SAMPLE = 2
COUNT_STATUS = 3
COUNT_MAX_STEPS = 4
COUNT_CONTACT_ONSETS = 5
COUNT_JACOBIANS = 6          # Jacobian evaluations (the Rosenbrock method)
COUNT_FACTORIZATIONS = 7     # LU factorizations of I - gamma h J (the Rosenbrock method)
COUNT_EXPLICIT_STEPS = 8     # accepted steps taken by the explicit (RKF45) step
COUNT_IMPLICIT_STEPS = 9     # accepted steps taken by the implicit (Rosenbrock) step
COUNT_SWITCHES = 10          # switches between them (the auto method)
N_COUNTERS = 11

STATUS_RUNNING = 0
STATUS_DONE = 1
STATUS_STEP_UNDERFLOW = 2
STATUS_NON_FINITE = 3
STATUS_STEP_BUDGET = 4
STATUS_NAMES = {STATUS_RUNNING: "running", STATUS_DONE: "done",
                STATUS_STEP_UNDERFLOW: "step size underflow",
                STATUS_NON_FINITE: "non-finite state", STATUS_STEP_BUDGET: "step budget used up"}

# --- contact onset log (``onsets``, rows of ONSET_*) ----------------------------------------
ONSET_TIME_S = 0
ONSET_APPROACH_M_S = 1       # normal velocity at the located onset
ONSET_IMPACT_VELOCITY_M_S = 2   # the delta-dot(-) the contact uses (floored)
N_ONSET = 3

# --- solver settings (``settings``) ------------------------------------------------------
SET_RTOL = 0
SET_ATOL_POSITION = 1
SET_ATOL_VELOCITY = 2
SET_MAX_STEP_S = 3
SET_MIN_STEP_S = 4
SET_SAMPLE_INTERVAL_S = 5    # 1 / sample rate (the Rosenbrock step's cap where friction is stiff)
SET_SAMPLE_RATE_HZ = 6       # output sample k is at SET_FIRST_SAMPLE_S + k / SET_SAMPLE_RATE_HZ
SET_FIRST_SAMPLE_S = 7       # the run's start (set by the run, like SET_MIN_STEP_S)
SET_STEP_CONTROL = 8         # STEP_CONTROL_CODES: how an accepted step sets the next one
N_SETTINGS = 9

STEP_CONTROL_ELEMENTARY = 0  # h_new = h (0.9 / err)^(1/(q+1)), the default
STEP_CONTROL_PI = 1          # Gustafsson's PI controller: the previous step's error too
STEP_CONTROL_CODES = {"elementary": STEP_CONTROL_ELEMENTARY, "pi": STEP_CONTROL_PI}

# --- integration methods (``solver.method``): one compiled loop per body runs them all; the
# code says which steps it takes (``core.auto``) --------------------------------------------------
METHOD_AUTO = 0              # RKF45 where nothing is stiff, ROS34PW2 where sticking makes it stiff
METHOD_RKF45 = 1             # the explicit step only (the reference)
METHOD_ROSENBROCK = 2        # the linearly implicit step only
METHOD_CODES = {"auto": METHOD_AUTO, "rkf45": METHOD_RKF45, "rosenbrock": METHOD_ROSENBROCK}

# --- evaluation record: what the model knows at one (t, y) ------------------------------
EV_ACCELERATION = 0          # 3, m/s^2
EV_NORMAL_FORCE = 3          # magnitude F_n >= 0, N
EV_FRICTION = 4              # 3, friction force on the head, N
EV_SLIDING_VELOCITY = 7      # 3, v_t at the contact point, m/s
EV_NORMAL = 10               # 3, n = p/|p| (zero at the exact center)
EV_LOAD = 13                 # 3, applied load in the cup frame, N (forcing channels 0-2)
EV_OMEGA = 16                # 3, head angular velocity, rad/s (forcing channels 3-5)
EV_PENETRATION = 19          # delta = |p| - c, m (negative: free flight)
EV_PENETRATION_RATE = 20     # d delta / dt = v . n, m/s
EV_STEM_ACCELERATION = 21    # 3, m/s^2 (zero with a rigid stem)
EV_HEAD_FORCE = 24           # 3, N: contact, friction and support damping on the head (a structure's input)
EV_FRICTION_LEVEL = 27       # the lubricated law's mu(t) (forcing channel FORCING_FRICTION; 0 for the other laws)
EV_CONTACT_STIFFNESS = 28    # K of F_n = K delta^1.5 here: the seat's, the rim's, or their blend (core.contact)
EV_EDGE_SHARE = 29           # the share of F_n the rim's edge carries (0 on the seat)
EV_RIM_ANGLE = 30            # beta: where on the edge's tube the contact sits, rad (0: where it meets the seat)
EV_RIG_FORCE = 31            # 3, N: the rig spring on the head (ISO 14242-4; written with the rig on only)
N_EV = 34

# --- output sample row ---------------------------------------------------------------------
OUT_POSITION = 0
OUT_VELOCITY = 3
OUT_EV = 6                   # the N_EV evaluation record follows
OUT_MOMENT = OUT_EV + N_EV   # 3, moment the femur supplies, N m
OUT_CONTACT_RADIUS = OUT_MOMENT + 3
OUT_CONTACT_PRESSURE = OUT_CONTACT_RADIUS + 1
OUT_IMPACT_VELOCITY = OUT_CONTACT_PRESSURE + 1
OUT_STEM_POSITION = OUT_IMPACT_VELOCITY + 1   # 3 (zero with a rigid stem)
OUT_STEM_VELOCITY = OUT_STEM_POSITION + 3     # 3
OUT_EDGE_PRESSURE = OUT_STEM_VELOCITY + 3     # Hertz peak pressure of the edge's elliptical patch, Pa
N_OUT = OUT_EDGE_PRESSURE + 1
