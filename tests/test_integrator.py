"""The compiled RKF45 against scipy, and its bookkeeping."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

import squeaklab
from squeaklab import Gait, core
from squeaklab.inputs.config import resolve_config
from squeaklab.core.rkf45 import RKF45_A, RKF45_B4, RKF45_B5, RKF45_C
from squeaklab.base.errors import IntegrationError
from squeaklab.inputs.gait import gait_from_config
from reference_model import ReferenceModel
from squeaklab.inputs.setup import prepare

WINDOW_START_S, WINDOW_S = 0.2, 0.0025   # 2.5 ms of stance: load ~2 kN, stick-slip


def test_tableau_is_consistent():
    assert np.allclose(RKF45_A.sum(axis=1), RKF45_C)      # row sums give the nodes
    assert RKF45_B5.sum() == pytest.approx(1.0) and RKF45_B4.sum() == pytest.approx(1.0)
    assert pytest.approx(0.5) == RKF45_B5 @ RKF45_C       # 2nd-order condition
    assert pytest.approx(1 / 5) == RKF45_B5 @ RKF45_C**4  # 5th-order quadrature condition


@pytest.fixture(scope="module")
def stance_start():
    cfg = resolve_config()
    before = squeaklab.simulate(cfg, duration_s=WINDOW_START_S)
    y0 = np.concatenate([before.position_m[-1], before.velocity_m_s[-1]])
    return cfg, y0, float(before.impact_velocity_m_s[-1])


def test_reference_rhs_is_the_same_model(stance_start):
    """The independent plain-Python model and the compiled one agree on f(t, y)."""
    cfg, y0, impact = stance_start
    table, knots_per_s = gait_from_config(cfg.gait).forcing_table()
    problem = prepare(cfg).problem
    reference = ReferenceModel(cfg, table, knots_per_s, impact)
    rng = np.random.default_rng(7)
    dydt = np.empty(6)
    for _ in range(300):
        y = y0 * (1 + 0.05 * rng.standard_normal(6))
        t = rng.uniform(0.0, 1.0)
        core.derivative(t, y, impact, problem, dydt)
        assert np.allclose(reference(t, y), dydt, rtol=1e-12, atol=1e-12 * np.abs(dydt).max())


@pytest.mark.parametrize("rtol, atol_p, atol_v", [(1e-6, 1e-10, 1e-6), (1e-9, 1e-13, 1e-9)])
def test_compiled_integrator_agrees_with_scipy_rk45(stance_start, rtol, atol_p, atol_v):
    cfg, y0, impact = stance_start
    problem = prepare(cfg).problem

    def rhs(t, y):
        out = np.empty(6)
        core.derivative(t, y, impact, problem, out)
        return out

    sol = solve_ivp(rhs, (WINDOW_START_S, WINDOW_START_S + WINDOW_S), y0, method="RK45",
                    rtol=rtol, atol=np.r_[[atol_p] * 3, [atol_v] * 3], dense_output=True)
    run = squeaklab.simulate(cfg, overrides={"solver.rtol": rtol, "solver.atol_position_m": atol_p,
                                             "solver.atol_velocity_m_s": atol_v},
                             initial_position_m=y0[:3], initial_velocity_m_s=y0[3:],
                             initial_impact_velocity_m_s=impact,
                             start_time_s=WINDOW_START_S, duration_s=WINDOW_S)
    assert sol.status == 0 and run.metadata["contact_onsets"] == 0
    position = sol.sol(run.time_s)[:3].T
    penetration = np.linalg.norm(position, axis=1) - cfg.implant.radial_clearance_m
    assert np.abs(penetration - run.penetration_m).max() < 0.01 * run.penetration_m.mean()
    if rtol <= 1e-9:
        # both converge to the same trajectory: within 100x the per-step tolerance after
        # ~2.5e4 steps of stick-slip
        tolerance = atol_p + rtol * np.abs(run.position_m).max()
        assert np.abs(position - run.position_m).max() < 100 * tolerance


def test_same_config_twice_is_bit_identical():
    a = squeaklab.simulate(duration_s=0.02)
    b = squeaklab.simulate(duration_s=0.02)
    assert a.arrays.keys() == b.arrays.keys()
    for name in a.arrays:
        assert np.array_equal(a.arrays[name], b.arrays[name]), name


def test_dense_output_is_exact_for_free_flight():
    """A constant force out of contact gives a parabola, which the cubic interpolant of
    the steps reproduces at every output sample."""
    cfg = {"gait": {"gravity_m_s2": 0.0}}
    run = squeaklab.simulate(cfg, gait=Gait.steady((0.0, 0.0, 300.0)), duration_s=1e-4)
    accel = 300.0 / run.metadata["derived"]["head_mass_kg"]
    assert run.penetration_m.max() < 0
    assert np.allclose(run.position_m[:, 2], 0.5 * accel * run.time_s**2, rtol=1e-9, atol=1e-18)
    assert np.allclose(run.acceleration_m_s2[:, 2], accel, rtol=1e-12)


def test_samples_are_on_the_fixed_grid(default_run):
    fs = default_run.metadata["sample_rate_Hz"]
    assert default_run.time_s.size == int(default_run.metadata["duration_s"] * fs) + 1
    assert np.allclose(np.diff(default_run.time_s), 1 / fs, rtol=1e-9)


def test_step_budget_failure_keeps_what_was_computed():
    with pytest.raises(IntegrationError) as caught:
        squeaklab.simulate(overrides={"solver.max_steps": 2000})
    message = str(caught.value)
    assert "step budget" in message and "solver.max_steps = 2000" in message
    assert "stopped at t = " in message
    partial = caught.value.result
    assert not partial.complete and partial.metadata["accepted_steps"] == 2000
    assert 1 < partial.time_s.size < 200_001
    assert np.all(np.isfinite(partial.position_m))


def test_metadata_records_what_the_run_used(default_run):
    md = default_run.metadata
    assert md["config"]["contact"]["model"] == "hunt-crossley"
    # the loop counts the accepted steps, each method its own: they must add up
    assert md["accepted_steps"] > 1000
    assert md["explicit_steps"] + md["implicit_steps"] == md["accepted_steps"]
    # the start from the centre overshoots into the first impact: at least one step is retried
    assert 0 < md["rejected_steps"] < md["accepted_steps"]
    assert md["lu_factorizations"] >= md["implicit_steps"]
    assert md["squeaklab_version"] == squeaklab.__version__
    # the first impact after the center start is 0.5-1 m/s (docs/model.md, "Numerics")
    record = md["impact_velocity_m_s"]
    assert 0.4 < record["first_onset_m_s"] < 1.0
    assert record["onset_count"] == md["contact_onsets"] == len(record["onsets"]) > 1
    times = [o["time_s"] for o in record["onsets"]]
    assert times == sorted(times)                               # in onset order
    assert record["onsets"][0]["used_m_s"] == record["first_onset_m_s"]
    # the delta-dot(-) in force at the end is the last onset's, and it is in the samples
    assert record["in_force_at_end_m_s"] == record["onsets"][-1]["used_m_s"]
    assert default_run.impact_velocity_m_s[-1] == record["in_force_at_end_m_s"]
    assert np.all(default_run.impact_velocity_m_s >= record["floor_m_s"])


def test_the_pi_controller_stops_the_step_swinging_at_a_stiff_structures_stability_limit():
    """RKF45 on the potted beam with its modes up to 30 kHz is bound by their stability: under
    the elementary controller the step swings across the limit (18 % of the trial steps rejected);
    the PI controller (solver.step_control = "pi") holds it below (< 1 %), in fewer steps, with the
    same penetration as a run at rtol 1e-9 (issue 30: the outlier f0 of RKF45 at its default rtol)."""
    base = ["stem.model=beam", "stem.support=clamped", "solver.method=rkf45", "stem.mode_cutoff_Hz=30000"]
    runs = {control: squeaklab.simulate(overrides=base + [f"solver.step_control={control}"], duration_s=0.05)
            for control in ("elementary", "pi")}
    reference = squeaklab.simulate(overrides=base + ["solver.rtol=1e-9"], duration_s=0.05)
    share = {c: r.metadata["rejected_steps"] / (r.metadata["accepted_steps"] + r.metadata["rejected_steps"])
             for c, r in runs.items()}
    assert share["elementary"] > 0.1 and share["pi"] < 0.01
    assert runs["pi"].metadata["accepted_steps"] < runs["elementary"].metadata["accepted_steps"]
    # the largest penetration is the first impact's (~30 us long, sampled every 5 us): both controllers at
    # rtol 1e-6 put its sample within 1e-3 of the rtol 1e-9 run's
    for run in runs.values():
        assert run.penetration_m.max() == pytest.approx(reference.penetration_m.max(), rel=1e-3)
