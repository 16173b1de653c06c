"""The liner's rim (issue 36): the edge's Hertz elliptical contact against an independent solution,
a force without a jump where the seat ends, the Jacobian in both zones, the ISO 14242-4 rig's
separation against statics, and runs that never reach the rim left as they were."""
import math

import numpy as np
import pytest
from scipy import integrate
from scipy.optimize import brentq

import squeaklab
from squeaklab import Gait, core
from squeaklab.core import layout as L
from squeaklab.inputs.parameters import derive
from squeaklab.inputs.rim import rim_rest
from squeaklab.inputs.setup import prepare

from reference_model import central_difference_jacobian

STEADY = Gait.steady((0.0, 0.0, 2000.0), (2.0, 0.0, 0.0))
# a liner of 160 deg, a steep and anteverted cup, so the edge's meridian is a general one
EDGE = {"implant": {"cup_coverage_deg": 160.0, "cup_inclination_deg": 55.0, "cup_anteversion_deg": 12.0,
                    "rim_radius_m": 1e-3},
        "contact": {"model": "hertz"}, "friction": {"law": "none"}, "gait": {"gravity_m_s2": 0.0}}


def _meridian(model, phi):
    """(e, theta-hat, rho-hat) of the cap's edge in the meridian of azimuth ``phi``."""
    pole = model[L.CUP_POLE:L.CUP_POLE + 3]
    first = np.cross(pole, [0.0, 1.0, 0.0])
    first /= np.linalg.norm(first)
    rho = math.cos(phi) * first + math.sin(phi) * np.cross(pole, first)
    edge = model[L.CAP_EDGE_ANGLE]
    return (math.cos(edge) * pole + math.sin(edge) * rho, -math.sin(edge) * pole + math.cos(edge) * rho, rho)


def _on_edge(model, beta, delta, phi=0.7):
    """The state of a head at rest pressed ``delta`` into the edge at tube angle ``beta``."""
    e, theta, _ = _meridian(model, phi)
    n = math.cos(beta) * e - math.sin(beta) * theta
    y = np.zeros(6)
    y[:3] = model[L.RIM_CIRCLE_M] * e - (model[L.HEAD_RADIUS_M] + model[L.RIM_RADIUS_M] - delta) * n
    return y


def _sample(setup, y):
    row = np.empty(L.N_OUT)
    core.write_sample(0.0, y, 0.5, setup.problem, row)
    return row


def _hertz_by_quadrature(delta, along, across, modulus):
    """F and p0 of Hertz's elliptical contact for relative curvatures (along <= across) at ``delta``,
    from the half-space integrals (Johnson 1985, 3.4) by quadrature, not by elliptic integrals:
    with C = 3F/(4 pi E*) and D(w) = sqrt((a^2 + w)(b^2 + w) w),
    delta = C int dw/D, A = C int dw/((a^2 + w) D), B = C int dw/((b^2 + w) D)."""
    def integral(k, extra):    # over w = exp(s), the a = 1 patch of axis ratio k
        def f(s):
            w = math.exp(s)
            value = w / math.sqrt((1.0 + w) * (k * k + w) * w)
            return value / (1.0 + w) if extra == "a" else value / (k * k + w) if extra == "b" else value
        return integrate.quad(f, -90.0, 90.0, limit=800, epsabs=0.0, epsrel=1e-11)[0]

    a_curv, b_curv = 0.5 * along, 0.5 * across
    k = brentq(lambda k: integral(k, "a") / integral(k, "b") - a_curv / b_curv, 1e-7, 1.0 - 1e-12, xtol=1e-15)
    i0, ia = integral(k, ""), integral(k, "a")
    a = math.sqrt(delta * ia / (a_curv * i0))
    c = delta * a / i0
    force = 4.0 * math.pi * modulus * c / 3.0
    return force, 3.0 * force / (2.0 * math.pi * a * a * k)


@pytest.mark.parametrize("beta_deg", [0.5, 3.0, 12.0])
def test_a_head_pressed_on_the_edge_follows_hertz_elliptical_contact(beta_deg):
    setup = prepare(EDGE, gait=STEADY)
    model = setup.model
    beta, delta = math.radians(beta_deg), 1e-6
    row = _sample(setup, _on_edge(model, beta, delta))
    assert row[L.OUT_EV + L.EV_PENETRATION] == pytest.approx(delta, rel=1e-6)
    assert row[L.OUT_EV + L.EV_EDGE_SHARE] == 1.0
    assert row[L.OUT_EV + L.EV_RIM_ANGLE] == pytest.approx(beta, rel=1e-6)
    rb, re, rc = model[L.HEAD_RADIUS_M], model[L.RIM_RADIUS_M], model[L.CUP_RADIUS_M]
    edge = model[L.CAP_EDGE_ANGLE]
    circle = (rc + re) * math.sin(edge)
    along = 1.0 / rb - math.sin(edge - beta) / (circle - re * math.sin(edge - beta))
    force, pressure = _hertz_by_quadrature(delta, along, 1.0 / rb + 1.0 / re, derive(setup.config).effective_modulus_Pa)
    assert row[L.OUT_EV + L.EV_NORMAL_FORCE] == pytest.approx(force, rel=0.01)
    assert row[L.OUT_EDGE_PRESSURE] == pytest.approx(pressure, rel=0.01)
    # a far smaller patch than the seat's under that force: the pressure of edge loading
    seat_radius = (0.75 * force * model[L.EFFECTIVE_RADIUS_M] / model[L.EFFECTIVE_MODULUS_PA]) ** (1 / 3)
    assert pressure > 10 * 1.5 * force / (math.pi * seat_radius ** 2)


def _forces_across_the_edge(setup, points, phi=0.7, swing=0.15, depth=1e-6):
    """Normal force and stiffness of a head whose centre swings through the cap's edge angle at
    |p| = c + depth, over ``points`` angles."""
    model = setup.model
    pole = model[L.CUP_POLE:L.CUP_POLE + 3]
    _, _, rho = _meridian(model, phi)
    edge = model[L.CAP_EDGE_ANGLE]
    angles = edge + np.linspace(-swing, swing, points)
    forces, stiffness = np.empty(points), np.empty(points)
    for i, angle in enumerate(angles):
        y = np.zeros(6)
        y[:3] = (model[L.CLEARANCE_M] + depth) * (math.cos(angle) * pole + math.sin(angle) * rho)
        row = _sample(setup, y)
        forces[i], stiffness[i] = row[L.OUT_EV + L.EV_NORMAL_FORCE], row[L.OUT_EV + L.EV_CONTACT_STIFFNESS]
    return angles - edge, forces, stiffness


def test_the_force_has_no_jump_where_the_seat_meets_the_edge():
    setup = prepare(EDGE, gait=STEADY)
    _, coarse, stiffness = _forces_across_the_edge(setup, 2001)
    _, fine, _ = _forces_across_the_edge(setup, 4001)
    # the stiffness falls from the seat's to the edge's ...
    assert stiffness[0] == setup.model[L.STIFFNESS_N_M15]
    assert stiffness[-1] < 0.5 * stiffness[0]
    # ... and the force with it, without a step: halving the spacing halves the largest change
    # between neighbours (a jump J would leave it at J)
    step_coarse, step_fine = np.abs(np.diff(coarse)).max(), np.abs(np.diff(fine)).max()
    assert step_fine == pytest.approx(0.5 * step_coarse, rel=0.1)
    assert step_coarse < 2e-3 * coarse.max()


@pytest.mark.parametrize("where", ["edge", "blend", "seat-near-edge"])
def test_the_jacobian_is_exact_on_the_edge_and_where_the_zones_blend(where):
    cfg = {**EDGE, "contact": {"model": "hunt-crossley"}, "friction": {"law": "stribeck"},
           "gait": {"gravity_m_s2": 0.0, "preset": "iso14242-4"}, "support": {"damping_N_s_m": 300.0}}
    setup = prepare(cfg, gait=STEADY)
    model = setup.model
    rng = np.random.default_rng(5)
    load, omega = np.array([0.0, 0.0, 2000.0]), np.array([2.0, 0.0, 0.0])
    if where == "edge":
        base = _on_edge(model, math.radians(2.0), 1e-6)
    else:
        pole = model[L.CUP_POLE:L.CUP_POLE + 3]
        _, _, rho = _meridian(model, 0.7)
        angle = model[L.CAP_EDGE_ANGLE] + (0.02 if where == "blend" else -0.02)
        base = np.zeros(6)
        base[:3] = (model[L.CLEARANCE_M] + 1e-6) * (math.cos(angle) * pole + math.sin(angle) * rho)
    shares = []
    for _ in range(10):
        y = base + np.r_[2e-9 * rng.standard_normal(3), 1e-3 * rng.standard_normal(3)]
        shares.append(_sample(setup, y)[L.OUT_EV + L.EV_EDGE_SHARE])
        analytic = np.empty((6, 6))
        core.state_jacobian(y, load, omega, 0.0, 0.5, model, None, analytic)
        numeric = central_difference_jacobian(setup.problem, y, 0.5)
        scale = np.abs(analytic).max(axis=0)
        assert np.all(np.abs(analytic - numeric) <= 1e-5 * scale + 1e-12), where
    if where == "edge":
        assert min(shares) == 1.0
    else:          # the blend, where K moves with p, on either side of the cap's edge
        assert min(shares) > 0.0 and max(shares) < 1.0


def test_the_iso_14242_4_rig_separates_the_head_as_statics_says_and_the_load_relocates_it(tmp_path):
    overrides = ["gait.preset=iso14242-4", "gait.cycles=2", "friction.law=none", "gait.gravity_m_s2=0",
                 "support.damping_N_s_m=300"]     # damping settles the rocking on the rim
    run = squeaklab.simulate(overrides=overrides)
    t, separation = run.time_s, -run.position_m[:, 0]
    share = run.edge_force_share
    for swing in ((0.80, 0.95), (1.80, 1.95)):
        window = (t >= swing[0]) & (t < swing[1])
        _, expected, _ = rim_rest(run.config, run.load_N[window].mean(axis=0))
        assert expected == pytest.approx(0.49e-3, rel=0.02)        # the preset, as its keys' doc says
        assert separation[window].mean() == pytest.approx(expected, rel=0.05)
        assert share[window].min() == 1.0
    stance = (t >= 1.2) & (t < 1.5)          # relocated: back on the seat, within the clearance
    assert share[stance].max() == 0.0
    assert np.abs(separation[stance]).max() < run.config.implant.radial_clearance_m
    assert run.edge_pressure_Pa[(t >= 0.8) & (t < 0.95)].min() > 10 * run.contact_pressure_Pa[stance].max()
    back = squeaklab.load_result(run.save(tmp_path / "edge.npz"))       # a file keeps the edge's arrays
    assert back.metadata["edge_contact"] and np.array_equal(back.edge_force_share, share)


def test_a_run_that_never_reaches_the_rim_does_not_depend_on_it():
    """The rim's keys change nothing, to the bit, where the contact stays far from the edge; and such
    a run holds no edge arrays."""
    runs = [squeaklab.simulate(overrides=extra, duration_s=0.03)
            for extra in ([], ["implant.rim_radius_m=0.004", "implant.cup_coverage_deg=165"])]
    assert runs[0].digest() == runs[1].digest()
    assert "edge_force_share" not in runs[0].arrays and not runs[0].metadata["edge_contact"]


@pytest.mark.parametrize("inclination_deg, anteversion_deg, coverage_deg", [(45, 15, 180), (60, -5, 164)])
def test_the_figures_cap_edge_is_the_circle_where_the_seat_ends(inclination_deg, anteversion_deg, coverage_deg):
    """The contact-path figure's rim: every point on the cup's sphere, coverage/2 from the pole, and
    the circle closed (its points spread over the whole turn)."""
    from squeaklab.analysis.paths import cap_edge_circle
    from squeaklab.inputs.rim import cup_pole

    pole = cup_pole(inclination_deg, anteversion_deg)
    ring = cap_edge_circle(pole, coverage_deg, 0.016)
    assert np.allclose(np.linalg.norm(ring, axis=1), 0.016, rtol=1e-12)
    assert np.allclose(np.degrees(np.arccos(ring @ pole / 0.016)), coverage_deg / 2, atol=1e-6)
    centre = ring[:-1].mean(axis=0)       # equally spaced over the turn: the centre is on the axis
    assert np.allclose(centre, 0.016 * math.cos(math.radians(coverage_deg / 2)) * pole, atol=1e-12)


def test_a_tone_that_only_rings_on_the_edge_is_not_counted_as_a_squeak_there():
    """squeak_in_edge_contact_s counts self-excited frames only: ISO 14242-4 in 25 % serum with the
    beam stem rests on the edge through swing and its vibration sounds there, but friction feeds
    no mode, so the run does not squeak and no squeak lies on the edge."""
    from squeaklab.analysis.run_analysis import edge_intervals, squeak_in_edge_contact_s
    from squeaklab.analysis.vibration import vibration_of_run
    from squeaklab.base.intervals import overlap_s

    run = squeaklab.simulate(overrides=["gait.preset=iso14242-4", "gait.cycles=2", "stem.model=beam",
                                        "friction.law=lubricated", "friction.lubricant=serum-25"])
    summary = squeaklab.squeak_summary(run)
    vibration = vibration_of_run(run)
    edge = edge_intervals(run, vibration.start_index)
    assert not summary.squeaks and summary.squeak_intervals_s == ()
    assert overlap_s(summary.intervals_s, edge) > 0.01          # it sounds on the edge ...
    assert squeak_in_edge_contact_s(run, vibration, summary) == 0.0      # ... without squeaking there
