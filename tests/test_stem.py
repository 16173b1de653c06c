"""The compliant femoral stem (docs/model.md, "The stem in the loop"): the two-body model, its
Jacobian, its modes against an independent eigen-solution, the stiff-stem limit, a
mode-coupling squeak under Coulomb friction checked in the time domain, and bad input."""
import json
import math

import numpy as np
import pytest
import scipy.linalg
from scipy.signal import hilbert

import squeaklab
from squeaklab import Gait
from squeaklab.inputs.config import resolve_config
from squeaklab.inputs.parameters import derive, stem_matrices
from squeaklab.inputs.setup import prepare
from squeaklab.linear.modes import Frozen, linearize, modal_frequencies_Hz, modes_at
from squeaklab.linear.stability import critical_friction, stability

from clirun import assert_one_line_error, run_cli

LOAD_N = 2000.0
OMEGA_RAD_S = 1.0
STEADY = Gait.steady((0.0, 0.0, LOAD_N), (OMEGA_RAD_S, 0.0, 0.0))
# the mode-coupling example of docs/model.md and the README: the default compliant stem
# (0.4 kg; axial 8 kHz along z, bending 2.0 and 2.2 kHz) under Coulomb friction, no gravity
TIGHT = {"rtol": 1e-9, "atol_position_m": 1e-16, "atol_velocity_m_s": 1e-12}


def coupling_case(mu: float, zeta: float = 0.02, **stem):
    return resolve_config({"friction": {"law": "coulomb", "dynamic": mu},
                           "stem": {"model": "compliant", "damping_ratio": zeta, **stem},
                           "gait": {"gravity_m_s2": 0.0}, "solver": TIGHT})


def steady_linearization(cfg):
    lin = linearize(prepare(cfg), Frozen(np.array([[0.0, 0.0, LOAD_N]]), np.array([[OMEGA_RAD_S, 0.0, 0.0]]),
                                         np.zeros(1), np.array([cfg.contact.reference_impact_velocity_m_s])))
    assert lin.in_contact[0]
    return lin.equilibria[0], lin.jacobians[0]


# --- a rigid stem's run does not depend on the [stem] keys ---------------------------------------

def test_rigid_stem_runs_are_fixed_to_the_bit():
    """The digest of a 50 ms default run (all arrays), to the bit: a change of the rigid model's
    numbers must be deliberate; and the same run with the [stem] keys changed while it stays rigid."""
    run = squeaklab.simulate(overrides=["gait.period_s=0.05", "solver.method=rkf45"])
    assert "stem_position_m" not in run.arrays
    assert run.digest() == "51e9a3d17068d71f"        # PI step control (the default since 0.6.0)
    other = squeaklab.simulate(overrides=["gait.period_s=0.05", "solver.method=rkf45", "stem.mass_kg=2",
                                          "stem.axial_frequency_Hz=500"])
    assert other.digest() == run.digest()
    assert resolve_config(overrides=["stem.mass_kg=2"]).identity() == resolve_config().identity()


# --- the two-body model ------------------------------------------------------------------------

def test_stem_matrices_follow_the_principal_frequencies():
    cfg = resolve_config({"stem": {"axis": [0.0, 1.0, 1.0], "bending_axis": [1.0, 1.0, 0.0]}})
    s = stem_matrices(cfg)
    assert np.allclose(s.directions @ s.directions.T, np.eye(3), atol=1e-12)
    m = cfg.stem.mass_kg
    for direction, f in zip(s.directions, s.frequencies_Hz):
        omega = 2 * math.pi * f
        assert direction @ s.stiffness_N_m @ direction == pytest.approx(m * omega ** 2, rel=1e-12)
        assert direction @ s.damping_N_s_m @ direction == pytest.approx(2 * cfg.stem.damping_ratio * m * omega,
                                                                       rel=1e-12)
    assert np.allclose(s.compliance_m_N @ s.stiffness_N_m, np.eye(3), atol=1e-9)


def test_compliant_jacobian_matches_central_differences():
    from squeaklab import core

    cfg = coupling_case(0.3)
    cfg = cfg.with_values({"friction.law": "stribeck", "friction.static": 0.3, "friction.dynamic": 0.2,
                           "support.damping_N_s_m": 50.0})
    gait = Gait.steady((300.0, -200.0, LOAD_N), (0.8, -0.4, 0.3))
    setup = prepare(cfg, gait=gait)
    model, stem, problem = setup.model, setup.stem, setup.problem
    load, omega = gait.load_cup_N(0.1), gait.omega_rad_s(0.1)
    _, y = setup.body.steady_sliding_state(model, load, omega)
    rng = np.random.default_rng(7)
    y[:3] *= 1.0 + 2e-3 * rng.standard_normal(3)         # off the equilibrium, still in contact
    y[3:6] = 1e-3 * rng.standard_normal(3)
    y[6:9] += 1e-6 * rng.standard_normal(3)
    y[9:12] = 1e-3 * rng.standard_normal(3)
    analytic = np.zeros((12, 12))
    core.state_jacobian(y, load, omega, 0.0, 0.5, model, stem, analytic)
    numeric = np.zeros((12, 12))
    for j in range(12):
        step = 1e-12 if j % 6 < 3 else 1e-7
        plus, minus = y.copy(), y.copy()
        plus[j] += step
        minus[j] -= step
        dp, dm = np.zeros(12), np.zeros(12)
        core.derivative(0.1, plus, 0.5, problem, dp)
        core.derivative(0.1, minus, 0.5, problem, dm)
        numeric[:, j] = (dp - dm) / (2 * step)
    scale = np.abs(analytic).max(axis=0) + 1e-30
    assert np.max(np.abs(analytic - numeric) / scale) < 1e-5


def test_frictionless_modes_are_the_generalized_eigenvalues_of_the_two_body_system():
    """M x'' + K x = 0 with M = diag(m_h I, m_s I) and K = [[K_c + K_s, -K_s], [-K_s, K_s]],
    K_c = k_n n n^T + F_n / (c + delta) (I - n n^T), k_n = 1.5 K delta^1/2, built here
    independently of the core."""
    cfg = resolve_config({"friction": {"law": "none"}, "contact": {"model": "hertz"},
                          "stem": {"model": "compliant", "damping_ratio": 0.0, "axis": [0.2, 0.1, 1.0],
                                   "bending_axis": [1.0, 0.0, 0.0]}, "gait": {"gravity_m_s2": 0.0}})
    equilibrium, jac = steady_linearization(cfg)
    d = derive(cfg)
    p = equilibrium[:3]
    r = np.linalg.norm(p)
    n = p / r
    delta = r - cfg.implant.radial_clearance_m
    k = d.contact_stiffness_N_m1_5
    fn = k * delta ** 1.5
    assert fn == pytest.approx(LOAD_N, rel=1e-9)
    kc = 1.5 * k * math.sqrt(delta) * np.outer(n, n) + fn / r * (np.eye(3) - np.outer(n, n))
    ks = stem_matrices(cfg).stiffness_N_m
    stiffness = np.block([[kc + ks, -ks], [-ks, ks]])
    mass = np.diag([d.head_mass_kg] * 3 + [cfg.stem.mass_kg] * 3)
    expected = np.sort(np.sqrt(scipy.linalg.eigh(stiffness, mass, eigvals_only=True)) / (2 * math.pi))
    found = modal_frequencies_Hz(jac)
    assert found.size == 6
    assert np.allclose(found, expected, rtol=5e-3)


def test_a_stiff_stem_is_the_rigid_model_with_the_stem_mass_on_the_head():
    """Stem frequencies at least 100x the head's modes: the pendulum frequency of the steady
    gait equals the rigid model's with head mass m_h + m_s (to 1 %)."""
    base = {"friction": {"law": "none"}, "contact": {"model": "hertz"}, "gait": {"gravity_m_s2": 0.0}}
    rigid_head = derive(resolve_config(base)).head_mass_kg
    stem_mass = 0.3
    rigid = resolve_config({**base, "implant": {"head_mass_kg": rigid_head + stem_mass}})
    _, rigid_jac = steady_linearization(rigid)
    rigid_modes = modal_frequencies_Hz(rigid_jac)           # two pendulum modes, one normal
    stiff = 100.0 * rigid_modes.max() * 1.01
    compliant = resolve_config({**base, "stem": {"model": "compliant", "mass_kg": stem_mass,
                                                 "axial_frequency_Hz": stiff, "bending_frequency_1_Hz": stiff,
                                                 "bending_frequency_2_Hz": stiff * 1.1, "damping_ratio": 0.0}})
    _, jac = steady_linearization(compliant)
    compliant_modes = modal_frequencies_Hz(jac)
    pendulum = math.sqrt(LOAD_N / ((rigid_head + stem_mass) * np.linalg.norm(steady_linearization(rigid)[0][:3])))
    assert rigid_modes[0] == pytest.approx(pendulum / (2 * math.pi), rel=1e-6)
    assert compliant_modes[:2] == pytest.approx(rigid_modes[:2], rel=1e-2)


def test_compliant_run_carries_the_load_through_the_stem_at_rest():
    """From the 'equilibrium' start under a steady load the head stays at its static
    penetration and the stem spring's force equals the load less the stem's weight."""
    cfg = resolve_config({"stem": {"model": "compliant"}, "friction": {"law": "none"},
                          "solver": {"initial_state": "equilibrium"}})
    run = squeaklab.simulate(cfg, gait=Gait.steady((0.0, 0.0, LOAD_N)), duration_s=0.005)
    assert {"stem_position_m", "stem_velocity_m_s", "stem_acceleration_m_s2"} <= set(run.arrays)
    weight = (derive(cfg).head_mass_kg + cfg.stem.mass_kg) * 9.81
    delta = ((LOAD_N - weight) / derive(cfg).contact_stiffness_N_m1_5) ** (2 / 3)
    # to the position tolerance the run was integrated with (solver.atol_position_m = 1e-10 m)
    assert run.penetration_m[-1] == pytest.approx(delta, abs=2 * cfg.solver.atol_position_m)
    stiffness = stem_matrices(cfg).stiffness_N_m
    spring = stiffness @ (run.stem_position_m[-1] - run.position_m[-1])
    # a stretch error of twice the position tolerance, through the stiffest direction
    tolerance_N = np.abs(stiffness).max() * 2 * cfg.solver.atol_position_m
    assert spring == pytest.approx([0.0, 0.0, LOAD_N - cfg.stem.mass_kg * 9.81], abs=tolerance_N)


def test_a_compliant_result_round_trips_with_its_stem_arrays(tmp_path):
    run = squeaklab.simulate(overrides=["stem.model=compliant"], duration_s=0.003)
    back = squeaklab.load_result(run.save(tmp_path / "c.npz"))
    for name in ("stem_position_m", "stem_velocity_m_s", "stem_acceleration_m_s2"):
        assert np.array_equal(back.arrays[name], run.arrays[name])


# --- mode coupling under Coulomb friction ----------------------------------------------------

def _time_domain(cfg, duration_s, amplitude_m=1e-11):
    """A run from the steady-sliding equilibrium nudged along the least stable mode: the growth
    rate and frequency of the head's tangential deviation, and its amplitude ratio end/start."""
    equilibrium, jac = steady_linearization(cfg)
    values, vectors = np.linalg.eig(jac)
    k = int(np.argmax(values.real))
    shape = np.real(vectors[:, k])
    y0 = equilibrium + amplitude_m * shape / np.linalg.norm(shape[:3])
    run = squeaklab.simulate(cfg, gait=STEADY, initial_position_m=y0[:3], initial_velocity_m_s=y0[3:6],
                             initial_stem_position_m=y0[6:9], initial_stem_velocity_m_s=y0[9:12],
                             initial_impact_velocity_m_s=cfg.contact.reference_impact_velocity_m_s,
                             duration_s=duration_s)
    deviation = run.position_m[:, 1] - equilibrium[1]       # along the sliding direction (-y)
    analytic = hilbert(deviation - deviation.mean())
    t = run.time_s
    window = (t > 0.25 * duration_s) & (t < 0.9 * duration_s)
    growth = np.polyfit(t[window], np.log(np.abs(analytic[window])), 1)[0]
    frequency = np.polyfit(t[window], np.unwrap(np.angle(analytic[window])), 1)[0] / (2 * math.pi)
    quarter = t.size // 4
    ratio = np.abs(deviation[-quarter:]).max() / np.abs(deviation[:quarter]).max()
    return values[k], growth, frequency, ratio


def test_mode_coupling_growth_and_frequency_agree_with_the_time_domain():
    cfg = coupling_case(0.3)
    lam, growth, frequency, _ = _time_domain(cfg, 0.02)
    assert lam.real > 100.0 and lam.imag / (2 * math.pi) > 5000.0
    assert growth == pytest.approx(lam.real, rel=0.10)
    assert frequency == pytest.approx(lam.imag / (2 * math.pi), rel=0.02)
    m = stability(cfg, [0.0], gait=STEADY)
    assert m.mechanism[0] == "mode coupling" and m.self_excited[0]
    low, high = m.coupled_modes_Hz[0]
    assert low < m.frequency_Hz[0] * 1.05 and high > m.frequency_Hz[0] * 0.95


def test_critical_friction_separates_decay_from_growth_and_rises_with_stem_damping():
    found = critical_friction(coupling_case(0.3), gait=STEADY, points=2, tolerance=1e-3)
    assert found.status == "found" and found.key == "friction.dynamic"
    assert found.mechanism == "mode coupling"
    *_, below = _time_domain(coupling_case(0.8 * found.value), 0.04)
    *_, above = _time_domain(coupling_case(1.2 * found.value), 0.04)
    assert below < 1.0 < 10.0 < above
    damped = critical_friction(coupling_case(0.3, zeta=0.05), gait=STEADY, points=2, tolerance=1e-3)
    assert damped.value > found.value + 0.05


def test_default_stribeck_with_a_compliant_stem_squeaks_by_negative_slope():
    m = stability(overrides=["stem.model=compliant"], points=100)
    assert m.self_excited.mean() > 0.5
    mechanisms = m.mechanism[m.self_excited]
    assert np.mean(mechanisms == "negative slope") > 0.5


# --- what users see ------------------------------------------------------------------------------

def test_modes_at_splits_every_mode_between_head_and_stem(tmp_path):
    cfg = coupling_case(0.3)
    table, = modes_at(prepare(cfg, gait=STEADY), [0.0])
    assert table.stem_moves and table.frequency_Hz.size >= 6
    assert np.allclose(table.head_energy_share + table.stem_energy_share, 1.0)
    assert np.allclose(np.linalg.norm(table.direction, axis=1), 1.0)
    out = tmp_path / "s"
    result = run_cli("stability", "--set", "stem.model=compliant", "--set", "friction.law=coulomb",
                     "--set", "friction.dynamic=0.3", "--points", "40", "--critical-friction",
                     "--modes-at", "0.1", "--modes-at", "0.5", "-o", out)
    assert result.exit_code == 0, result.output
    assert {"modes.csv", "modes.png", "root_locus.png"} <= {p.name for p in out.iterdir()}
    rows = (out / "modes.csv").read_text().splitlines()
    assert rows[0].startswith("time_s,mode,frequency_Hz,growth_rate_1_s")
    assert len(rows) - 1 >= 12
    summary = json.loads((out / "stability.json").read_text())
    assert summary["critical_friction"]["key"] == "friction.dynamic"
    assert summary["critical_friction"]["mechanism"] == "mode coupling"
    assert "critical friction.dynamic" in result.stdout


def test_body_stem_needs_a_compliant_run(tmp_path):
    rigid = squeaklab.simulate(duration_s=0.003).save(tmp_path / "r.npz")
    assert_one_line_error(run_cli("listen", rigid, "--body", "stem"), "this run has a rigid stem")
    assert_one_line_error(run_cli("analyze", rigid, "--body", "stme"), "--body = 'stme': must be one of head, stem")


@pytest.mark.parametrize("setting, fragment", [
    ("stem.mass_kg=-1", "stem.mass_kg = -1: must be a number in [0.01, 20] kg"),
    ("stem.axis=[0, 0, 0]", "stem.axis = [0, 0, 0]: must be three finite numbers"),
    ("stem.axis=[0, 1]", "stem.axis = [0, 1]: must be three finite numbers"),
    ("stem.bending_axis=[0, 0, 2]", "stem.bending_axis = [0.0, 0.0, 2.0]: must not be parallel to stem.axis"),
    ("stem.axial_frequency_Hz=5", "stem.axial_frequency_Hz = 5: must be a number in [100, 1e+07] Hz"),
    ("stem.damping_ratio=nan", "stem.damping_ratio = nan: must be a number in [0, 2]"),
    ("stem.model=flexible", "stem.model = 'flexible': must be one of rigid, compliant"),
])
def test_bad_stem_input_is_one_line(tmp_path, setting, fragment):
    model = [] if setting.startswith("stem.model") else ["--set", "stem.model=compliant"]
    result = run_cli("simulate", *model, "--set", setting, "-o", tmp_path / "x.npz")
    assert_one_line_error(result, fragment)
    assert not (tmp_path / "x.npz").exists()


def test_sweep_critical_friction_on_coulomb_varies_its_coefficient(tmp_path):
    out = tmp_path / "sweep"
    result = run_cli("sweep", "--set", "stem.model=compliant", "--set", "friction.law=coulomb",
                     "--param", "stem.damping_ratio=0.02,0.05", "--critical-friction", "--executor", "serial",
                     "--quiet", "-o", out)
    assert result.exit_code == 0, result.output
    import csv
    rows = list(csv.DictReader((out / "summary.csv").open()))
    assert [r["friction_key"] for r in rows] == ["friction.dynamic"] * 2
    assert [r["onset_mechanism"] for r in rows] == ["mode coupling"] * 2
    assert float(rows[1]["critical_friction"]) > float(rows[0]["critical_friction"])
    assert "critical friction.dynamic" in result.stdout


# --- the stem's own report ------------------------------------------------------------------------

def test_the_force_through_the_stem_from_the_heads_equation_is_the_spring_damper_force():
    """``analysis.stem.stem_force_N`` (m_h (a + g) + F_n n - F_f + c v, from the head's arrays
    alone) against K_s (x_s - p) + C_s (v_s - v) computed from the stem's own arrays."""
    from squeaklab.analysis.stem import stem_force_N

    cfg = resolve_config({"stem": {"model": "compliant"}, "friction": {"law": "coulomb", "dynamic": 0.2},
                          "support": {"damping_N_s_m": 500.0}})
    run = squeaklab.simulate(cfg, duration_s=0.05)
    matrices = stem_matrices(cfg)
    spring = ((run.stem_position_m - run.position_m) @ matrices.stiffness_N_m.T
              + (run.stem_velocity_m_s - run.velocity_m_s) @ matrices.damping_N_s_m.T)
    # both in double precision from the same state: rounding of forces of ~3 kN
    assert np.allclose(stem_force_N(run), spring, rtol=0, atol=1e-8 * np.abs(spring).max())


def test_a_stem_analysis_has_its_own_section_names_folders_and_titles(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)                  # listen writes audio_out/ here
    run = squeaklab.simulate({"stem": {"model": "compliant"}, "friction": {"law": "coulomb", "dynamic": 0.2}},
                             duration_s=0.4).save(tmp_path / "s.npz")
    result = run_cli("analyze", run, "--body", "stem", "-q")
    assert result.exit_code == 0, result.output
    assert "stem vibration: squeaks yes (mode coupling)" in result.stdout
    folder = tmp_path / "s-stem-report"
    summary = json.loads((folder / "summary.json").read_text())
    stem = summary["stem"]
    assert stem["analyzed_body"] == "stem" and stem["model"].startswith("compliant stem")
    # the stem passes the mode-coupling squeak to the head: its force peaks at the squeak's pitch
    f0 = summary["squeak"]["phases"]["whole"]["f0_dominant_Hz"]
    assert stem["force_dominant_Hz"] == pytest.approx(f0, abs=100.0)       # Welch bins of 50 Hz
    assert 0.0 < stem["stem_acceleration_share"] < 1.0
    report = (folder / "report.md").read_text()
    assert report.startswith("# squeaklab report: the stem's vibration")
    assert "## Stem vibration" in report and "## The stem's own motion" in report and "Head vibration" not in report
    assert (folder / "figures" / "stem_motion.png").is_file()
    listened = run_cli("listen", run, "--body", "stem")
    assert listened.exit_code == 0 and "audio_out/s-stem.wav" in listened.stdout
    assert (tmp_path / "audio_out" / "s-stem.wav").is_file()
