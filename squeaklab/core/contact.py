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

A second contact zone (the rim) is one more depth here, the deepest of the two being the event,
and its share of ``carried``.
"""
from __future__ import annotations

import math

from . import layout as L
from .common import hermite
from .jit import inline_kernel

# an onset found right at the start of a step still advances time by this fraction of it
MIN_ONSET_FRACTION = 1e-6


@inline_kernel
def head_distance(y):
    """|p|: the head centre's distance from the cup's, m."""
    px, py, pz = y[L.Y_HEAD_POSITION], y[L.Y_HEAD_POSITION + 1], y[L.Y_HEAD_POSITION + 2]
    return math.sqrt(px * px + py * py + pz * pz)


@inline_kernel
def depth(y, model):
    """delta = |p| - c of the head at state ``y`` (negative: free flight), m."""
    return head_distance(y) - model[L.CLEARANCE_M]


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
    rate = (y[p] * y[v] + y[p + 1] * y[v + 1] + y[p + 2] * y[v + 2]) / head_distance(y)
    floor = model[L.IMPACT_VELOCITY_FLOOR_M_S]
    carried = rate if rate > floor else floor
    count = counters[L.COUNT_CONTACT_ONSETS]
    if count < onsets.shape[0]:
        onsets[count, L.ONSET_TIME_S] = t
        onsets[count, L.ONSET_APPROACH_M_S] = rate
        onsets[count, L.ONSET_IMPACT_VELOCITY_M_S] = carried
    counters[L.COUNT_CONTACT_ONSETS] = count + 1
    peak = (1.25 * model[L.MASS_KG] * carried * carried / model[L.STIFFNESS_N_M15]) ** 0.4
    return carried, 0.1 * peak / carried
