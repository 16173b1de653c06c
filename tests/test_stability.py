"""The linear stability map against analytic limits, central differences and the time domain."""
import json
import math

import numpy as np
import pytest

import squeaklab
from squeaklab import Gait, core
from squeaklab.inputs.config import resolve_config
from squeaklab.linear.stability import calibrate_damping, critical_friction, stability
from squeaklab.inputs.parameters import derive
from squeaklab.inputs.setup import prepare

from clirun import assert_one_line_error, run_cli
from reference_model import central_difference_jacobian

LOAD_N, OMEGA = 2000.0, 2.0
STEADY = Gait.steady((0.0, 0.0, LOAD_N), (OMEGA, 0.0, 0.0))
NO_GRAVITY = {"gait": {"gravity_m_s2": 0.0}}
FRICTIONS = {
    "stribeck": {}, "coulomb": {"law": "coulomb", "dynamic": 0.15}, "none": {"law": "none"},
}


def with_friction(**friction):
    return {**NO_GRAVITY, "friction": friction}


def hertz_numbers(cfg):
    """Static penetration under LOAD_N, pendulum and Hertz normal frequencies (analytic)."""
    d = derive(resolve_config(cfg)).as_dict()
    m, k, c = d["head_mass_kg"], d["contact_stiffness_N_m1_5"], cfg.get("implant", {}).get(
        "radial_clearance_m", 50e-6)
    return m, k, c


def steady_sliding(cfg, load=(0.0, 0.0, LOAD_N), omega=(OMEGA, 0.0, 0.0)):
    """(iterations, the steady-sliding state, the parameter vector) of a config, rigid stem."""
    setup = prepare(cfg, gait=STEADY)
    used, y = setup.body.steady_sliding_state(setup.model, np.array(load), np.array(omega))
    return used, y, setup.model


def eigen_at_equilibrium(cfg, impact=0.5):
    load, omega = np.array([0.0, 0.0, LOAD_N]), np.array([OMEGA, 0.0, 0.0])
    used, y, model = steady_sliding(cfg)
    assert used > 0
    jac = np.empty((6, 6))
    core.state_jacobian(y, load, omega, 0.0, impact, model, None, jac)
    return y, np.linalg.eigvals(jac)


@pytest.mark.parametrize("friction", list(FRICTIONS), ids=list(FRICTIONS))
@pytest.mark.parametrize("contact", ["hunt-crossley", "lankarani-nikravesh", "hertz", "flores"])
def test_analytic_jacobian_equals_central_differences_of_the_compiled_rhs(friction, contact):
    cfg = {"friction": FRICTIONS[friction], "contact": {"model": contact},
           "support": {"damping_N_s_m": 300.0}}
    load, omega = np.array([0.0, 0.0, LOAD_N]), np.array([OMEGA, 0.0, 0.0])
    rng = np.random.default_rng(11)
    _, y_eq, model = steady_sliding(cfg)
    problem = prepare(cfg, gait=STEADY).problem
    for _ in range(20):   # states near, not at, the equilibrium: moving, sliding, compressing
        y = y_eq + np.r_[1e-7 * rng.standard_normal(3), 1e-3 * rng.standard_normal(3)]
        analytic = np.empty((6, 6))
        core.state_jacobian(y, load, omega, 0.0, 0.5, model, None, analytic)
        numeric = central_difference_jacobian(problem, y, 0.5)
        scale = np.abs(analytic).max(axis=0)       # per column: position vs velocity units
        assert np.all(np.abs(analytic - numeric) <= 1e-5 * scale + 1e-12), (friction, contact)


def test_equilibrium_leans_by_the_friction_angle_and_balances_the_load():
    cfg = with_friction(law="coulomb", dynamic=0.15)
    y, _ = eigen_at_equilibrium(cfg)
    n = y[:3] / np.linalg.norm(y[:3])
    assert math.degrees(math.acos(n[2])) == pytest.approx(math.degrees(math.atan(0.15)), abs=1e-9)
    dydt = np.empty(6)
    core.derivative(0.0, y, 0.5, prepare(cfg, gait=STEADY).problem, dydt)
    mass = derive(resolve_config(cfg)).head_mass_kg
    assert np.abs(dydt[3:]).max() * mass < 1e-9 * LOAD_N   # at rest: forces balance


def test_frictionless_modes_are_the_pendulum_and_the_hertz_contact():
    cfg = with_friction(law="none")
    m_kg, k, c = hertz_numbers(cfg)
    delta = (LOAD_N / k) ** (2 / 3)
    pendulum_Hz = math.sqrt(LOAD_N / (m_kg * (c + delta))) / (2 * math.pi)
    hertz_Hz = math.sqrt(1.5 * k * math.sqrt(delta) / m_kg) / (2 * math.pi)
    assert pendulum_Hz == pytest.approx(3594, abs=1)        # 32 mm head (docs/model.md, "Linear stability")
    m = stability(cfg, [0.0], gait=STEADY)
    omega = 2 * math.pi * m.frequency_Hz[0]
    assert m.frequency_Hz[0] == pytest.approx(pendulum_Hz, rel=5e-3) and m.motion[0] == "tangential"
    assert abs(m.oscillatory_growth_rate_1_s[0]) <= 1e-3 * omega and not m.unstable[0]
    # the normal mode, damped by d F_n / d delta-dot: Hunt-Crossley's 1.5 alpha F_n whatever delta-dot(-),
    # the LN law's 0.75 (1 - c_e^2) F_n / delta-dot(-)
    alpha = resolve_config(cfg).contact.damping_s_m
    lankarani = {**cfg, "contact": {"model": "lankarani-nikravesh"}}
    for config, impact, damping_s_m in ((cfg, 0.5, 1.5 * alpha), (cfg, 0.01, 1.5 * alpha),
                                        (lankarani, 0.5, 0.75 * (1 - 0.9**2) / 0.5)):
        _, values = eigen_at_equilibrium(config, impact=impact)
        normal = values[np.argmax(values.imag)]
        assert normal.imag / (2 * math.pi) == pytest.approx(hertz_Hz, rel=5e-3)
        assert normal.real == pytest.approx(-LOAD_N * damping_s_m / (2 * m_kg), rel=1e-3)


def test_coulomb_friction_leaves_the_sliding_mode_neutral():
    cfg = with_friction(law="coulomb", dynamic=0.15)
    m = stability(cfg, [0.0], gait=STEADY)
    assert abs(m.oscillatory_growth_rate_1_s[0]) <= 1e-3 * 2 * math.pi * m.frequency_Hz[0]
    assert m.frequency_Hz[0] == pytest.approx(m.pendulum_frequency_Hz[0], rel=0.01)


@pytest.mark.parametrize("friction, growth, frequency", [
    ({}, 6.7e3, 3440.0), ({"static": 0.02, "dynamic": 0.0133}, 9.1e2, 3590.0),
    ({"static": 0.30, "dynamic": 0.20}, 1.3e4, 2970.0)])
def test_negative_stribeck_slope_makes_the_sliding_mode_grow(friction, growth, frequency):
    """docs/model.md's stability table (32 mm, 2 kN, 2 rad/s, gravity off): growth ~ F_n |mu'| / (2 m)."""
    m = stability(with_friction(**friction), [0.0], gait=STEADY)
    assert m.growth_rate_1_s[0] == pytest.approx(growth, rel=0.03)
    assert m.frequency_Hz[0] == pytest.approx(frequency, rel=0.01)
    assert m.unstable[0] and m.motion[0] == "tangential"


def _growth_in_the_time_domain(cfg, amplitude_m=1e-11, top_m=1e-8):
    """Start at the steady-sliding equilibrium, nudged along the sliding direction; fit the
    half-cycle peaks of the displacement while it is small (linear)."""
    linear = stability(cfg, [0.0], gait=STEADY)
    _, y, _ = steady_sliding(cfg)
    start = y[:3] + np.array([0.0, amplitude_m, 0.0])
    rate, freq = linear.growth_rate_1_s[0], linear.frequency_Hz[0]
    run = squeaklab.simulate(cfg, gait=STEADY, initial_position_m=start,
                             initial_impact_velocity_m_s=0.5,
                             duration_s=math.log(top_m / amplitude_m) / rate + 5 / freq)
    x = np.abs(run.position_m[:, 1] - y[1])
    t = run.time_s
    peaks = np.flatnonzero((x[1:-1] > x[:-2]) & (x[1:-1] >= x[2:])) + 1
    over = np.flatnonzero(x > top_m)
    peaks = peaks[(t[peaks] > 1 / freq) & (peaks < (over[0] if over.size else x.size))]
    assert peaks.size >= 5
    measured_rate = np.polyfit(t[peaks], np.log(x[peaks]), 1)[0]
    measured_freq = 0.5 * (peaks.size - 1) / (t[peaks[-1]] - t[peaks[0]])
    return rate, freq, measured_rate, measured_freq


@pytest.mark.parametrize("method", ["rkf45", "rosenbrock"])
@pytest.mark.parametrize("damping", [0.0, 500.0])
def test_linear_growth_and_frequency_match_the_simulated_onset(damping, method):
    """Growth within 2 % (measured 0.3 % with either method), frequency within 2 %."""
    cfg = {**NO_GRAVITY, "support": {"damping_N_s_m": damping},
           "solver": {"rtol": 1e-10, "atol_position_m": 1e-16, "atol_velocity_m_s": 1e-12, "method": method}}
    rate, freq, measured_rate, measured_freq = _growth_in_the_time_domain(cfg)
    assert rate > 0
    assert measured_freq == pytest.approx(freq, rel=0.02)
    assert measured_rate == pytest.approx(rate, rel=0.02)


def test_support_damping_gives_the_seed_model_an_onset():
    assert critical_friction().status == "squeaks at the lowest friction searched"
    damped = {"support": {"damping_N_s_m": 5000.0}}
    found = critical_friction(damped, tolerance=1e-3)
    assert found.status == "found" and 0.01 < found.value < 1.0
    ratio = found.dynamic_ratio
    just_below = {"support": damped["support"], "friction": {"static": found.value - 2e-3,
                                                             "dynamic": ratio * (found.value - 2e-3)}}
    at = {"support": damped["support"], "friction": {"static": found.value, "dynamic": ratio * found.value}}
    assert not stability(just_below).unstable.any() and stability(at).unstable.any()
    # more support damping, later onset
    assert critical_friction({"support": {"damping_N_s_m": 8000.0}}).value > found.value


def test_calibrated_damping_puts_the_onset_at_the_target():
    cal = calibrate_damping(0.30)
    assert cal.critical.value == pytest.approx(0.30, abs=2e-3)
    assert 1e3 < cal.damping_N_s_m < 1e5
    mass = derive(resolve_config()).head_mass_kg
    assert cal.modal_damping_ratio == pytest.approx(
        cal.damping_N_s_m / (2 * mass * 2 * math.pi * cal.pendulum_frequency_Hz))


@pytest.fixture(scope="module")
def calibrated():
    cal = calibrate_damping(0.30)
    return cal.damping_N_s_m, cal.critical.value


def test_time_domain_follows_the_map_below_and_above_the_critical_friction(calibrated):
    """With the calibrated support damping: a design the map calls stable everywhere does not
    squeak over a whole gait cycle; one 20 % above its critical friction does."""
    from squeaklab.analysis.squeak import squeak_summary

    damping, critical = calibrated
    verdicts = {}
    for factor in (0.8, 1.2):
        cfg = {"support": {"damping_N_s_m": damping},
               "friction": {"static": factor * critical, "dynamic": factor * critical * 2 / 3}}
        assert stability(cfg).unstable.any() == (factor > 1)
        summary = squeak_summary(squeaklab.simulate(cfg))
        verdicts[factor] = (summary.squeaks, summary.whole.kind == "squeak", summary.whole.mechanism)
    assert verdicts == {0.8: (False, False, ""), 1.2: (True, True, "negative slope")}


def test_map_of_the_default_gait_and_its_files(tmp_path):
    out = tmp_path / "st"
    result = run_cli("stability", "--out", out, "--critical-friction", "--quiet")
    assert result.exit_code == 0, result.output
    assert {p.name for p in out.iterdir()} == {"stability.csv", "stability.json", "stability.png"}
    summary = json.loads((out / "stability.json").read_text())
    assert summary["points"] == 500 and summary["unstable_fraction"] == 1.0
    assert summary["critical_friction"]["status"] == "squeaks at the lowest friction searched"
    header = (out / "stability.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["time_s", "growth_rate_1_s", "frequency_Hz", "damping_ratio"]


@pytest.mark.parametrize("args, fragment", [
    (["--points", "1"], "--points = 1: must be a whole number in [2, 100000]"),
    (["--calibrate-damping", "3"], "--calibrate-damping = 3.0: must be in (0.001, 1)"),
    (["--critical-friction", "--set", "friction.law=none"], "a critical friction needs friction to search"),
    (["--run", "missing.npz"], "no such file"),
])
def test_stability_bad_input(tmp_path, args, fragment):
    out = tmp_path / "st"
    assert_one_line_error(run_cli("stability", "--out", out, *args), fragment)
    assert not out.exists()
