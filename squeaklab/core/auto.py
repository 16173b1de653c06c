"""The automatic method, ``solver.method = "auto"`` (the default): RKF45 where nothing is stiff,
ROS34PW2 where the explicit step is bound by stability, switched as the run goes (the idea of
Petzold's LSODA, with a Rosenbrock method as the stiff one), compiled.

The stiffness is friction's: while the contact sticks (|v_t| < v0) the friction force rises
with a slope of about 2 mu F_n / v0, a real eigenvalue near -1e8 1/s, and RKF45 is stable
only for h |lambda| <= 3.68 (``RKF45_STABILITY_LIMIT``, from its tableau), however smooth the
motion is. ``model.velocity_rate`` estimates that eigenvalue from the evaluation record at
every accepted step, so the explicit step pays a few operations for the test and no Jacobian.

Which step is cheaper per simulated second: an explicit step of h_ex costs one unit, an
implicit step of h_im costs ``cost_ratio`` units (its Jacobian, LU factorization and four
solves against RKF45's six right-hand sides), so the implicit one wins when
cost_ratio * h_ex < h_im. With the explicit step at its stability limit h_ex = 3.68 / rate and
the implicit step at the longest it may take (``rosenbrock.capped_step``) or the one it took:

- explicit -> implicit when the explicit step is stability-bound (h rate > half the limit)
  and ``margin`` * cost_ratio * h_ex < h_im;
- implicit -> explicit when h_ex > ``margin`` * h_im / cost_ratio;

each after ``hold_steps`` steps in a row (hysteresis, so a stick-slip cycle does not make it
chatter). The first explicit step after a switch is capped at h_ex.

``pinned`` makes it one method or the other (``solver.method = "rkf45"`` or ``"rosenbrock"``:
``layout.METHOD_CODES``) without switching. It is a run-time value of the one ``Auto`` type, so
numba compiles the integration loop once per body for all three methods; each of the two
methods' own code (its workspace, counting, Jacobian memory) stays theirs, called from here.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from . import layout as L
from . import common, rkf45, rosenbrock
from .jit import implements, inline_kernel, kernel
from .model import velocity_rate
from .rkf45 import RKF45
from .rosenbrock import Rosenbrock, capped_step

RKF45_STABILITY_LIMIT = 3.6778     # |R(-x)| <= 1 for x up to this (RKF45's 5th-order solution)

# the switching state (AutoWork.memory)
MEMORY_MODE = 0                    # EXPLICIT or IMPLICIT
MEMORY_STREAK = 1                  # accepted steps in a row that favour the other step
MEMORY_FIRST_CAP_S = 2             # a cap for the next explicit step (0: none)
MEMORY_STICK = 3                   # running fraction of the recent time the contact stuck
MEMORY_EXPONENT = 4                # the error exponent of the step in use
N_MEMORY = 5
EXPLICIT = 0.0
IMPLICIT = 1.0


class Auto(NamedTuple):
    """RKF45 and ROS34PW2, switched by stiffness (see the module docstring), or ``pinned`` to one."""
    explicit: RKF45 = RKF45()
    implicit: Rosenbrock = Rosenbrock()
    pinned: int = L.METHOD_AUTO     # METHOD_AUTO switches; METHOD_RKF45 or METHOD_ROSENBROCK does not
    cost_ratio: float = 3.0         # an implicit step's cost in explicit steps
    margin: float = 2.0             # how much cheaper the implicit step must be to switch to it
    hold_steps: int = 8             # for this many accepted steps in a row
    release_margin: float = 1.0     # how much cheaper the explicit step must be to switch back
    release_steps: int = 1          # for this many accepted steps in a row
    stick_window_s: float = 1e-3    # the running fraction of time in stick is over about this long
    stick_fraction: float = 0.03    # and must be at least this for the implicit step


class AutoWork(NamedTuple):
    """Each method's own workspace (the loop's f0 is the explicit one's), and the switching state."""
    explicit: tuple
    implicit: tuple
    memory: np.ndarray


@implements(common.workspace, allocates=True)
def workspace(method, n):
    explicit, f0 = rkf45.workspace(method.explicit, n)
    implicit, _ = rosenbrock.workspace(method.implicit, n)     # its stage 1 reads the loop's f0, not its own
    work = AutoWork(explicit, implicit, np.empty(N_MEMORY))
    restart(method, work)
    return work, f0


@inline_kernel
def implicit(work):
    """Whether the step in use is the implicit one."""
    return work.memory[MEMORY_MODE] == IMPLICIT


@inline_kernel
def enter(method, work, mode, first_cap_s):
    """Take the step ``mode`` from now on: the one place the mode and what follows from it are set
    (its error exponent; a cap on the first explicit step)."""
    memory = work.memory
    memory[MEMORY_MODE] = mode
    memory[MEMORY_FIRST_CAP_S] = first_cap_s
    if mode == IMPLICIT:
        memory[MEMORY_EXPONENT] = rosenbrock.error_exponent(method.implicit, work.implicit)
    else:
        memory[MEMORY_EXPONENT] = rkf45.error_exponent(method.explicit, work.explicit)


@implements(common.restart, inline=True)
def restart(method, work):
    rkf45.restart(method.explicit, work.explicit)
    rosenbrock.restart(method.implicit, work.implicit)
    enter(method, work, IMPLICIT if method.pinned == L.METHOD_ROSENBROCK else EXPLICIT, 0.0)
    work.memory[MEMORY_STREAK] = work.memory[MEMORY_STICK] = 0.0


@implements(common.step_cap, inline=True)
def step_cap(method, work, step, t, carried, problem, counters):
    if implicit(work):
        return rosenbrock.step_cap(method.implicit, work.implicit, step, t, carried, problem, counters)
    cap = rkf45.step_cap(method.explicit, work.explicit, step, t, carried, problem, counters)
    first_cap = work.memory[MEMORY_FIRST_CAP_S]
    return min(cap, first_cap) if first_cap > 0.0 else cap


@implements(common.trial_step, inline=True)
def trial_step(method, work, step, t, h, carried, problem, track_penetration, counters):
    if implicit(work):
        return rosenbrock.trial_step(method.implicit, work.implicit, step, t, h, carried, problem,
                                     track_penetration, counters)
    return rkf45.trial_step(method.explicit, work.explicit, step, t, h, carried, problem, track_penetration,
                            counters)


@implements(common.error_exponent, inline=True)
def error_exponent(method, work):
    return work.memory[MEMORY_EXPONENT]


@implements(common.step_accepted, inline=True)
def step_accepted(method, work, step, h, carried, problem, counters):
    if implicit(work):
        rosenbrock.step_accepted(method.implicit, work.implicit, step, h, carried, problem, counters)
    else:
        rkf45.step_accepted(method.explicit, work.explicit, step, h, carried, problem, counters)
    if method.pinned == L.METHOD_AUTO and choose(method, work.memory, step.ev, h, carried, problem.model,
                                                 problem.body, problem.settings, counters):
        enter(method, work, EXPLICIT if implicit(work) else IMPLICIT, work.memory[MEMORY_FIRST_CAP_S])


@kernel
def choose(method, memory, ev, h, carried, model, body, settings, counters):
    """Whether to switch to the other step after an accepted step of ``h`` with the record ``ev``
    (the rules of the module docstring); counts a switch, and leaves in MEMORY_FIRST_CAP_S the
    cap for the step after it."""
    implicit_now = memory[MEMORY_MODE] == IMPLICIT
    vx, vy, vz = ev[L.EV_SLIDING_VELOCITY], ev[L.EV_SLIDING_VELOCITY + 1], ev[L.EV_SLIDING_VELOCITY + 2]
    stuck = ev[L.EV_NORMAL_FORCE] > 0.0 and vx * vx + vy * vy + vz * vz < model[L.V0_M_S] ** 2
    weight = min(1.0, h / method.stick_window_s)
    memory[MEMORY_STICK] += weight * ((1.0 if stuck else 0.0) - memory[MEMORY_STICK])
    if not implicit_now:
        memory[MEMORY_FIRST_CAP_S] = 0.0
        if memory[MEMORY_STICK] < method.stick_fraction:     # sticking is rare here: stay explicit
            memory[MEMORY_STREAK] = 0.0
            return False
    rate = velocity_rate(ev, carried, model, body)
    explicit_h = RKF45_STABILITY_LIMIT / rate if rate > 0.0 else np.inf
    implicit_h = capped_step(settings[L.SET_MAX_STEP_S], settings[L.SET_SAMPLE_INTERVAL_S], rate)
    if implicit_now:
        other_is_better = method.cost_ratio * explicit_h > method.release_margin * implicit_h
    else:
        other_is_better = (h * rate > 0.5 * RKF45_STABILITY_LIMIT
                           and method.margin * method.cost_ratio * explicit_h < implicit_h)
    memory[MEMORY_STREAK] = memory[MEMORY_STREAK] + 1.0 if other_is_better else 0.0
    if memory[MEMORY_STREAK] < (method.release_steps if implicit_now else method.hold_steps):
        return False
    memory[MEMORY_STREAK] = 0.0
    counters[L.COUNT_SWITCHES] += 1
    memory[MEMORY_FIRST_CAP_S] = explicit_h if implicit_now else 0.0
    return True
