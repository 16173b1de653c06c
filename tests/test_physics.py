"""The model against the numbers physics gives (docs/model.md, "Checks")."""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import squeaklab
from squeaklab import Gait
from squeaklab.inputs.config import resolve_config
from squeaklab.inputs.parameters import derive

from conftest import HEAD_28MM, angle_deg, with_sections

G = 9.81


def derived(cfg):
    return derive(resolve_config(cfg)).as_dict()


def test_stiffness_and_mass_of_the_28mm_head():
    d = derived(HEAD_28MM)
    assert d["contact_stiffness_N_m1_5"] == pytest.approx(5.00e11, rel=5e-3)
    assert d["head_mass_kg"] == pytest.approx(0.0502, abs=5e-5)
    assert d["head_inertia_kg_m2"] == pytest.approx(0.4 * d["head_mass_kg"] * 0.014**2)


METHODS = pytest.mark.parametrize("method", ["rkf45", "rosenbrock"])


@METHODS
def test_settled_penetration_under_constant_load_is_hertzian(method):
    cfg = with_sections(HEAD_28MM, {"friction": {"law": "none"}, "solver": {"method": method}})
    run = squeaklab.simulate(cfg, gait=Gait.steady((0.0, 0.0, 2000.0)), duration_s=0.02)
    d = run.metadata["derived"]
    net_load = 2000.0 - d["head_mass_kg"] * G     # gravity is part of the load it carries
    expected = (net_load / d["contact_stiffness_N_m1_5"]) ** (2.0 / 3.0)
    assert expected == pytest.approx(2.52e-6, abs=0.005e-6)
    settled = run.penetration_m[run.time_s > 0.015]
    assert settled.mean() == pytest.approx(expected, rel=1e-3)
    # it started at the center, so the first contact was a real impact
    assert run.metadata["impact_velocity_m_s"]["first_onset_m_s"] > 1.0


@METHODS
def test_sliding_head_settles_at_the_friction_angle(method):
    """Constant load, head turning at 2 rad/s about an axis normal to it, Coulomb mu: the
    contact normal leans atan(mu) from the load (the in-line oscillation about that angle
    is not damped by constant-magnitude friction, so we compare the time mean)."""
    cfg = with_sections(HEAD_28MM, {"friction": {"law": "coulomb", "dynamic": 0.15}, "solver": {"method": method}})
    run = squeaklab.simulate(cfg, gait=Gait.steady((0.0, 0.0, 2000.0), (2.0, 0.0, 0.0)),
                             duration_s=0.05)
    mass = run.metadata["derived"]["head_mass_kg"]
    net = np.array([0.0, 0.0, 2000.0 - mass * G])
    later = run.time_s >= 0.01
    lean = angle_deg(run.contact_normal[later], net)
    assert lean.mean() == pytest.approx(math.degrees(math.atan(0.15)), abs=0.05)
    # sliding all the while: the friction force is mu F_n, and the normal carries the rest
    friction = np.linalg.norm(run.friction_force_N[later], axis=1)
    assert np.all(np.linalg.norm(run.sliding_velocity_m_s[later], axis=1) > 10 * 1e-4)   # 10 v0: past the rise
    np.testing.assert_allclose(friction / run.normal_force_N[later], 0.15, rtol=1e-9)


@METHODS
def test_small_tangential_oscillation_is_a_pendulum_of_length_c_plus_delta(method):
    cfg = with_sections(HEAD_28MM, {"friction": {"law": "none"}, "solver": {"method": method}})
    d = derived(cfg)
    mass, c = d["head_mass_kg"], 50e-6
    net = 2000.0 - mass * G
    delta = (net / d["contact_stiffness_N_m1_5"]) ** (2.0 / 3.0)
    tilt = math.radians(0.5)
    start = (c + delta) * np.array([math.sin(tilt), 0.0, math.cos(tilt)])
    run = squeaklab.simulate(cfg, gait=Gait.steady((0.0, 0.0, 2000.0)),
                             initial_position_m=start, duration_s=0.01)
    x = run.position_m[:, 0] - run.position_m[:, 0].mean()
    t = run.time_s
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    crossings = t[up] - x[up] * (t[up + 1] - t[up]) / (x[up + 1] - x[up])
    measured = (crossings.size - 1) / (crossings[-1] - crossings[0])
    expected = math.sqrt(net / (mass * (c + delta))) / (2 * math.pi)
    assert expected == pytest.approx(4.38e3, abs=5.0)
    assert measured == pytest.approx(expected, rel=5e-3)


def _rebound_ratio_reference(cfg, impact_speed):
    """Independent 1-D impact of the same law with scipy DOP853."""
    r = resolve_config(cfg)
    d = derive(r).as_dict()
    e = r.contact.restitution
    damping_s_m = {"hertz": 0.0, "lankarani-nikravesh": 0.75 * (1 - e * e) / impact_speed,
                   "hunt-crossley": 1.5 * r.contact.damping_s_m, "flores": 8 * (1 - e) / (5 * e) / impact_speed
                   }[r.contact.model]
    k, m = d["contact_stiffness_N_m1_5"], d["head_mass_kg"]

    def rhs(_, s):
        delta, rate = s
        force = k * max(delta, 0.0) ** 1.5 * (1 + damping_s_m * rate)
        return [rate, -max(force, 0.0) / m]

    def separated(_, s):
        return s[0]
    separated.terminal, separated.direction = True, -1
    sol = solve_ivp(rhs, (0, 1e-2), [1e-30, impact_speed], method="DOP853", rtol=1e-11,
                    atol=[1e-18, 1e-12], events=separated)
    return -sol.y_events[0][0][1] / impact_speed


def _impact(contact, impact_speed, solver=None):
    """A head moving at ``impact_speed`` 1 um short of the cup, no load, no gravity: (config, run)."""
    cfg = with_sections(HEAD_28MM, {"contact": contact, "friction": {"law": "none"}, "gait": {"gravity_m_s2": 0.0},
                                    "solver": solver or {}})
    gap = 1e-6
    run = squeaklab.simulate(cfg, gait=Gait.steady((0.0, 0.0, 0.0)),
                             initial_position_m=(50e-6 - gap, 0.0, 0.0),
                             initial_velocity_m_s=(impact_speed, 0.0, 0.0),
                             duration_s=2 * gap / impact_speed + 1e-4)
    return cfg, run


@pytest.mark.parametrize("law, impact_speed", [
    ("lankarani-nikravesh", 0.05), ("lankarani-nikravesh", 0.5),
    ("hunt-crossley", 0.05), ("hunt-crossley", 0.5), ("flores", 0.5), ("hertz", 0.5)])
def test_impact_rebound_matches_an_independent_integration(law, impact_speed):
    cfg, run = _impact({"model": law, "restitution": 0.9}, impact_speed)
    # one impact: 100 us after it the head has not crossed the 100 um cup diameter
    assert run.metadata["contact_onsets"] == 1
    # the onset was located: delta-dot(-) is the approach speed itself
    onset = run.metadata["impact_velocity_m_s"]["onsets"][0]
    assert onset["approach_m_s"] == pytest.approx(impact_speed, rel=1e-6)
    assert onset["used_m_s"] == onset["approach_m_s"]
    assert run.penetration_m[-1] < 0          # separated again by the end
    ratio = -run.velocity_m_s[-1, 0] / impact_speed
    assert ratio == pytest.approx(_rebound_ratio_reference(cfg, impact_speed), rel=5e-3)
    if law == "hertz":
        assert ratio == pytest.approx(1.0, abs=1e-4)  # purely elastic


def test_hunt_crossley_restitution_in_its_limits():
    """A slow impact rebounds at e = 1 - alpha v (Hunt & Crossley 1975's limit: the energy the
    damping takes over an elastic impact is alpha m v^3, so e^2 = 1 - 2 alpha v); and alpha =
    0.75 (1 - c_e^2) / (1.5 v) is the seed's law at its own delta-dot(-) v, so at that speed
    the two rebound alike (docs/model.md, "Contact damping")."""
    alpha = resolve_config(HEAD_28MM).contact.damping_s_m
    slow = 0.01       # 1 - e = 1.5e-3: integrated tightly, or the step's energy error would be of its size
    tight = {"rtol": 1e-10, "atol_position_m": 1e-16, "atol_velocity_m_s": 1e-12}
    e = -_impact({}, slow, tight)[1].velocity_m_s[-1, 0] / slow
    assert (1.0 - e) / (alpha * slow) == pytest.approx(1.0, rel=5e-3)
    first_impact = 0.63                       # the default start's at the center (metadata first_onset_m_s)
    seed_alpha = 0.75 * (1.0 - 0.9 ** 2) / (1.5 * first_impact)
    assert seed_alpha == pytest.approx(alpha, rel=0.01)
    hunt = -_impact({"damping_s_m": seed_alpha}, first_impact)[1].velocity_m_s[-1, 0]
    seed = -_impact({"model": "lankarani-nikravesh", "restitution": 0.9}, first_impact)[1].velocity_m_s[-1, 0]
    assert hunt == pytest.approx(seed, rel=1e-4)


@pytest.mark.parametrize("preset", ["iso14242-1", "walking"])
def test_ideal_joint_normal_follows_the_load(preset, frictionless_run):
    run = (frictionless_run if preset == "iso14242-1"
           else squeaklab.simulate({"friction": {"law": "none"}, "gait": {"preset": preset}}))
    # from the center start the head needs ~0.2 ms to reach the cup; allow 5 ms
    loaded = (np.linalg.norm(run.load_N, axis=1) > 500.0) & (run.time_s > 5e-3)
    assert loaded.mean() > 0.4
    lean = angle_deg(run.contact_normal[loaded], run.load_N[loaded])
    assert lean.max() < 0.5
    if preset == "walking":   # the load turns with the femur: the test is not trivial
        swing = np.ptp(angle_deg(run.load_N[loaded], run.load_N[loaded][0]))
        assert swing > 5.0


def test_moment_and_contact_stress_follow_their_formulas(default_run):
    run = default_run
    d = run.metadata["derived"]
    rb = run.metadata["config"]["implant"]["head_radius_m"]
    i = int(np.argmax(run.normal_force_N))
    fn = run.normal_force_N[i]
    a = (3 * fn * d["effective_radius_m"] / (4 * d["effective_modulus_Pa"])) ** (1 / 3)
    assert run.contact_radius_m[i] == pytest.approx(a, rel=1e-12)
    assert run.contact_pressure_Pa[i] == pytest.approx(3 * fn / (2 * np.pi * a * a), rel=1e-12)
    # friction moment about the head center; the inertial term is I * d(omega)/dt
    domega = np.gradient(run.angular_velocity_rad_s, run.time_s, axis=0)
    friction_moment = -rb * np.cross(run.contact_normal, run.friction_force_N)
    expected = d["head_inertia_kg_m2"] * domega + friction_moment
    assert np.allclose(run.moment_Nm[1:-1], expected[1:-1], atol=1e-6)
    assert np.abs(friction_moment).max() > 1.0   # friction moments of the order mu F R_b


def test_default_run_is_in_contact_through_stance_and_squeaks_in_the_audible_band(default_run):
    run = default_run
    assert run.complete
    stance = (run.time_s > 0.05) & (run.time_s < 0.55)
    assert (run.penetration_m[stance] > 0).mean() > 0.99
    # The squeak is the tangential "pendulum" mode sqrt(F/(m(c + delta)))/2 pi at the local
    # net load (docs/model.md), slowed by the sticking in each cycle: the f0 of every sounding
    # frame stays below it, and the typical frame sounds at 60-95 % of it.
    from squeaklab.analysis.squeak import analyze_run_squeak

    squeak = analyze_run_squeak(run)
    d, c = run.derived, run.config.implant.radial_clearance_m
    net = np.linalg.norm(run.load_N - np.array([0.0, 0.0, d.head_mass_kg * G]), axis=1)
    pendulum = np.sqrt(net / (d.head_mass_kg * (c + np.maximum(run.penetration_m, 0.0)))) / (2 * np.pi)
    sounding = squeak.verdict.sounding
    ratio = squeak.track.f0_Hz[sounding] / np.interp(squeak.track.time_s[sounding], run.time_s, pendulum)
    assert sounding.mean() > 0.9 and ratio.max() <= 1.0
    assert 0.6 <= np.median(ratio) <= 0.95
