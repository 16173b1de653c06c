"""Each analysis on an input whose answer is known, or against an independent computation."""
import itertools
import math

import numpy as np
import pytest

import squeaklab
from squeaklab.analysis import loads, paths
from squeaklab.base.intervals import intervals_where
from squeaklab.analysis import track_f0
from squeaklab.analysis.filters import butter_sos, running_min_max, sosfiltfilt
from squeaklab.analysis.harmonics import harmonic_analysis
from squeaklab.analysis.spectral import spectrogram, spectrograms
from squeaklab.analysis.squeak import analyze_run_squeak, squeak_summary, weighted_median
from squeaklab.analysis.stickslip import phase_fractions, stick_slip_windows
from squeaklab.analysis.verdict import squeak_verdict
from squeaklab.analysis.vibration import principal_axis, ringdown_s, settled_index, vibration_of_run
from squeaklab.inputs.gait import femur_rotation

from signals import cents, tone
from synthetic import synthetic_result


# --- filters and spectrograms against scipy ------------------------------------------------

@pytest.mark.parametrize("order, cutoff, fs, btype", [
    (4, 150.0, 200_000.0, "highpass"), (8, 20_000.0, 200_000.0, "lowpass"),
    (4, 50.0, 200_000.0, "lowpass"), (3, 1000.0, 48_000.0, "highpass")])
def test_butterworth_and_zero_phase_filtering_equal_scipy(order, cutoff, fs, btype):
    from scipy.signal import butter, sosfiltfilt as scipy_sosfiltfilt, sosfreqz

    reference = butter(order, cutoff, btype=btype, fs=fs, output="sos")
    ours = butter_sos(order, cutoff, fs, btype)
    _, h_ref = sosfreqz(reference, 2048, fs=fs)
    _, h_ours = sosfreqz(ours, 2048, fs=fs)
    assert np.abs(h_ref - h_ours).max() < 1e-9
    x = np.random.default_rng(1).standard_normal((20_000, 3)).cumsum(axis=0)
    pad = int(3 * fs / cutoff)
    expected = scipy_sosfiltfilt(reference, x, axis=0, padlen=min(pad, x.shape[0] - 1))
    assert np.abs(sosfiltfilt(ours, x, pad) - expected).max() <= 1e-8 * np.abs(expected).max()


@pytest.mark.parametrize("size", [1, 2, 7, 1000])
def test_running_min_max_equal_scipy_ndimage(size):
    from scipy.ndimage import maximum_filter1d, minimum_filter1d

    x = np.random.default_rng(2).standard_normal((5000, 2))
    low, high = running_min_max(x, size)
    assert np.array_equal(low, minimum_filter1d(x, size, axis=0, mode="nearest"))
    assert np.array_equal(high, maximum_filter1d(x, size, axis=0, mode="nearest"))


def test_spectrogram_equals_scipy_short_time_fft_and_conserves_power():
    from scipy.signal import ShortTimeFFT
    from scipy.signal.windows import hann

    fs, f, amplitude = 48000, 3000.0, 2.0
    t = np.arange(fs) / fs
    x = amplitude * np.sin(2 * np.pi * f * t) + 0.1 * np.random.default_rng(4).standard_normal(t.size)
    s = spectrogram(x, fs, window_s=0.02, dynamic_range_dB=400)
    n, hop = 960, 240
    stft = ShortTimeFFT(hann(n, sym=False), hop=hop, fs=fs, fft_mode="onesided2X", scale_to="psd")
    ref = stft.spectrogram(x - x.mean())
    lo, hi = stft.lower_border_end[1] - stft.p_min, stft.upper_border_begin(x.size)[1] - stft.p_min
    keep = stft.f <= 20000
    assert np.allclose(s.time_s, stft.t(x.size)[lo:hi])
    assert np.abs(s.power_dB - 10 * np.log10(ref[keep, lo:hi])).max() < 1e-9
    mean_psd = (10 ** (s.power_dB / 10)).mean(axis=1)
    assert s.frequency_Hz[np.argmax(mean_psd)] == pytest.approx(f, abs=s.resolution_Hz)
    assert np.sum(mean_psd) * s.resolution_Hz == pytest.approx(amplitude**2 / 2 + 0.01 * 20 / 24, rel=0.02)
    assert s.resolution_Hz == pytest.approx(50.0) and s.overlap == pytest.approx(0.75)


def test_total_spectrogram_is_the_sum_of_the_axes_and_shares_their_scale():
    fs = 48000
    x = np.random.default_rng(5).standard_normal((fs, 3)) * [1.0, 2.0, 0.5]
    total, axes = spectrograms(x, fs)
    floor = total.power_dB.max() - total.dynamic_range_dB
    assert all(a.power_dB.min() >= floor - 1e-9 for a in axes)          # one floor for all three
    unclipped = np.all([a.power_dB > floor + 1e-6 for a in axes], axis=0)
    assert unclipped.mean() > 0.99
    summed = sum(10 ** (a.power_dB / 10) for a in axes)
    assert np.allclose(10 * np.log10(summed[unclipped]), total.power_dB[unclipped], atol=1e-9)


# --- the vibration pipeline ----------------------------------------------------------------

def _rotation(seed=3):
    q, _ = np.linalg.qr(np.random.default_rng(seed).standard_normal((3, 3)))
    return q * np.sign(np.linalg.det(q))


def test_vibration_pipeline_trims_filters_and_finds_the_axes():
    fs = 200_000
    t = np.arange(int(0.3 * fs)) / fs
    direction = np.array([1.0, 2.0, 2.0]) / 3.0
    acc = np.outer(10 * np.sin(2 * np.pi * 2500 * t), direction) + 100 * np.column_stack(
        [np.sin(2 * np.pi * t), np.cos(2 * np.pi * t), t])                  # gait: removed
    acc[:500] += 5000.0                                                      # settling clicks
    penetration = np.full(t.size, 2e-6)
    penetration[:500:100] = -1e-6                                            # bounces, then contact
    impact = np.full(t.size, 0.5)
    impact[:600] = np.repeat([0.9, 0.7, 0.6, 0.55, 0.52, 0.5], 100)
    run = synthetic_result(t, acceleration_m_s2=acc, penetration_m=penetration, impact_velocity_m_s=impact)
    start = settled_index(impact, penetration, fs)
    assert start == 500                       # the last onset, followed by 10 ms of contact
    vib = vibration_of_run(run)
    # then the start-up ring-down of the linear map's decaying modes (the contact's, here)
    assert 0.0 < vib.ringdown_s < 0.01
    assert vib.ringdown_s == pytest.approx(ringdown_s(run, start), abs=1.0 / fs)     # to the sample
    begin = start + round(vib.ringdown_s * fs)
    assert vib.start_index == begin and vib.start_s == pytest.approx(t[begin])
    assert np.allclose(vib.principal_axis, direction, atol=1e-3)
    middle = slice(4000, -4000)
    assert np.allclose(vib.acceleration_m_s2[middle] @ direction, 10 * np.sin(2 * np.pi * 2500 * t[begin:][middle]),
                       atol=0.05)
    assert np.allclose(vib.tangential_axes @ vib.mean_normal, 0.0, atol=1e-12)   # in the contact plane
    assert np.allclose(principal_axis(np.outer(t, -direction)), direction)


def test_a_run_too_short_to_analyze_says_so():
    t = np.arange(2000) / 200_000
    with pytest.raises(squeaklab.base.errors.SqueaklabError, match="the analysis needs at least 50 ms"):
        vibration_of_run(synthetic_result(t))


def test_pitch_and_verdict_do_not_depend_on_the_frame_orientation(default_run):
    """Rotate every vector array of a real run by an arbitrary rotation: the same f0 track
    (to far below 1 cent) and the same sounding intervals."""
    rotation = _rotation()
    rotated = squeaklab.Result({k: (v @ rotation.T if v.ndim == 2 else v) for k, v in default_run.arrays.items()},
                               default_run.metadata)
    a, b = analyze_run_squeak(default_run), analyze_run_squeak(rotated)
    both = a.track.voiced & b.track.voiced
    assert both.sum() > 90 and np.array_equal(a.track.voiced, b.track.voiced)
    assert np.median(np.abs(cents(a.track.f0_Hz[both], b.track.f0_Hz[both]))) <= 1.0
    assert np.abs(cents(a.track.f0_Hz[both], b.track.f0_Hz[both])).max() < 1e-3
    assert a.verdict.intervals_s == b.verdict.intervals_s


def test_default_run_is_voiced_over_the_settled_contact(default_run):
    sq = analyze_run_squeak(default_run)
    settled = default_run.time_s[-1] - vibration_of_run(default_run).start_s
    assert sq.track.voiced.sum() * sq.track.hop_s >= 0.95 * settled
    assert sq.summary.squeaks and 400 <= sq.summary.whole.f0_dominant_Hz <= 7500   # Walter et al.


def test_frictionless_run_is_silent_and_voices_only_in_its_first_impacts_ring_down(frictionless_run):
    """Without friction nothing feeds a vibration: the verdict is silent, and the only frames above
    the voicing level are the ring-down of the first impact (2 of 99 frames, at 21 and 31 ms, in an
    RKF45 run at rtol 1e-8 as under the default; none after 40 ms)."""
    sq = analyze_run_squeak(frictionless_run)
    assert sq.summary.whole.kind == "silent" and not sq.summary.squeaks
    assert np.all(sq.track.time_s[sq.track.voiced] < 0.04) and sq.track.voiced.mean() <= 0.03
    assert not np.any(np.isfinite(sq.track.f0_Hz[sq.track.time_s >= 0.04]))


@pytest.fixture(scope="module")
def head_sizes(default_run):
    runs = {0.016: squeak_summary(default_run)}
    for radius in (0.014, 0.018, 0.020):
        runs[radius] = squeak_summary(squeaklab.simulate({"implant": {"head_radius_m": radius}}))
    return dict(sorted(runs.items()))


def test_per_phase_squeak_pitch_falls_with_head_size(head_sizes):
    """Smaller heads squeak higher (Askari et al. 2014, Fig. 7): the stance and swing
    medians and the dominant f0 fall strictly with the head radius."""
    for key in ("stance", "swing"):
        medians = [getattr(s, key).f0_median_Hz for s in head_sizes.values()]
        assert all(a > b for a, b in itertools.pairwise(medians)), (key, medians)
    dominant = [s.whole.f0_dominant_Hz for s in head_sizes.values()]
    assert all(a > b for a, b in itertools.pairwise(dominant)), dominant


# --- pitch, verdict, per-phase summary -------------------------------------------------------

def test_squeak_verdict_on_a_tone_burst_and_on_noise():
    fs = 48000
    rng = np.random.default_rng(5)
    t, x, _ = tone(2755.0, fs, 2.0, 4)
    burst = np.where((t > 0.5) & (t < 1.5), 50.0 * x, 0.0) + 0.05 * rng.standard_normal(t.size)
    track = track_f0(burst, fs, min_level=1.0)
    v = squeak_verdict(track)
    assert v.squeaks and np.median(track.f0_Hz[v.sounding]) == pytest.approx(2755.0, rel=1e-3)
    assert v.sounding_s == pytest.approx(1.0, abs=0.06)
    assert v.intervals_s[0][0] == pytest.approx(0.5, abs=0.04)
    quiet = 0.05 * rng.standard_normal(t.size)
    assert not squeak_verdict(track_f0(quiet, fs, min_level=1.0)).squeaks


def test_a_tone_far_below_the_level_gate_is_not_voiced():
    fs = 48000
    _, x, _ = tone(2000.0, fs, 1.0, 3)
    assert track_f0(x, fs).voiced.all()
    assert not track_f0(1e-3 * x, fs, min_level=1.0).voiced.any()


def test_weighted_median():
    assert weighted_median(np.array([1.0, 2.0, 3.0]), np.array([1.0, 1.0, 10.0])) == 3.0
    assert weighted_median(np.array([1.0, 2.0, 3.0]), np.array([5.0, 1.0, 1.0])) == 1.0
    assert math.isnan(weighted_median(np.array([]), np.array([])))


def test_squeak_summary_per_gait_phase():
    """A constructed run: a loud 2.5 kHz squeak in stance (high load) and a quieter
    1.2 kHz one in swing; the phase rule, medians and energy-weighted dominant f0 follow.
    The head slides (2 rad/s) under the default Stribeck friction, so the linear map calls
    every frame self-excited."""
    fs = 200_000
    t = np.arange(int(1.0 * fs)) / fs
    stance = t < 0.6
    load = np.where(stance, 3000.0, 300.0)
    vib = np.where(stance, 100.0 * np.sin(2 * np.pi * 2500 * t), 10.0 * np.sin(2 * np.pi * 1200 * t))
    acc = np.outer(vib, [0.0, 1.0, 0.0])
    run = synthetic_result(t, acceleration_m_s2=acc, load_N=np.outer(load, [0.0, 0.0, 1.0]),
                           angular_velocity_rad_s=np.tile([2.0, 0.0, 0.0], (t.size, 1)))
    s = squeak_summary(run)
    assert s.squeaks and s.stance_threshold_N == pytest.approx(300 + 0.25 * 2700)
    assert s.stance.f0_median_Hz == pytest.approx(2500, rel=1e-3)
    assert s.swing.f0_median_Hz == pytest.approx(1200, rel=1e-3)
    assert s.stance.sounding_s == pytest.approx(0.6, abs=0.03) and s.swing.sounding_s == pytest.approx(0.4, abs=0.03)
    # energy: stance is 20 dB louder, so the whole-cycle dominant f0 is the stance pitch,
    # while the plain median sits in the larger share of frames
    assert s.whole.f0_dominant_Hz == pytest.approx(2500, rel=1e-3)
    row = s.row().as_dict()
    assert row["f0_stance_Hz"] == s.stance.f0_median_Hz and row["squeaks"] is True


# --- stick and slip --------------------------------------------------------------------------

def _square_stick(duty, frequency_Hz, fs=200_000, seconds=0.2, v0=1e-4):
    t = np.arange(int(seconds * fs)) / fs
    phase = (t * frequency_Hz) % 1.0
    speed = np.where(phase < duty, 1e-6, 1e-2)
    return t, np.outer(speed, [1.0, 0.0, 0.0]), v0


@pytest.mark.parametrize("duty, frequency", [(0.3, 2000.0), (0.5, 1200.0), (0.7, 800.0)])
def test_stick_duty_and_alternation_rate_of_a_constructed_stick_slip(duty, frequency):
    """Whole periods per 5 ms window: the rate is exact, the duty cycle within the one
    sample per period by which the constructed square wave's edges can move."""
    t, v, v0 = _square_stick(duty, frequency)
    w = stick_slip_windows(t, v, v0)
    inner = slice(1, -1)
    assert np.allclose(w.duty[inner], duty, atol=frequency / 200_000)
    assert np.allclose(w.alternation_Hz[inner], frequency)
    assert np.all(w.label == "stick-slip") and phase_fractions(w.phases())["stick-slip"] == 1.0


def test_stick_slip_classes_merge_into_intervals_and_gross_vs_micro_slip():
    fs, v0 = 200_000, 1e-4
    t = np.arange(int(0.3 * fs)) / fs
    speed = np.full(t.size, 1e-2)
    speed[t < 0.1] = 1e-6                                                   # stick
    alternating = (t >= 0.2) & ((t * 2000).astype(int) % 2 == 0)
    speed[alternating] = 1e-6                                              # stick-slip
    w = stick_slip_windows(t, np.outer(speed, [1.0, 0.0, 0.0]), v0)
    assert [(p.label, round(p.start_s, 3), round(p.end_s, 3)) for p in w.phases()] == [
        ("stick", 0.0, 0.1), ("slip", 0.1, 0.2), ("stick-slip", 0.2, 0.3)]
    f = 2000.0
    gross = np.outer(0.03 + 0.01 * np.sin(2 * np.pi * f * t), [1.0, 0.0, 0.0])     # never reverses
    micro = np.outer(0.01 + 0.03 * np.sin(2 * np.pi * f * t), [1.0, 0.0, 0.0])     # reverses
    assert stick_slip_windows(t, gross, v0).gross_slip.all()
    assert not stick_slip_windows(t, micro, v0).gross_slip.any()


# --- harmonics, paths, loads -------------------------------------------------------------------

def test_harmonics_are_recovered_exactly_and_channels_add_as_a_norm():
    fs = 200000
    t = np.arange(int(0.04 * fs)) / fs
    amps = [10e-9, 3e-9, 1e-9]
    slow = 2.5e-6 + 1e-7 * t                       # the gait trend is removed
    x = slow + sum(a * np.sin(2 * np.pi * 2800 * (k + 1) * t + k) for k, a in enumerate(amps))
    h = harmonic_analysis(t, x, at_s=0.02, window_s=0.02, n_harmonics=4)
    assert h.fundamental_Hz == pytest.approx(2800.0, rel=1e-4)
    assert np.allclose(h.amplitudes[:3], amps, rtol=1e-3)
    assert h.amplitudes[3] < 1e-12
    assert h.thd == pytest.approx(math.hypot(3, 1) / 10, rel=1e-3)
    three = harmonic_analysis(t, np.outer(x - slow, [0.6, 0.8, 0.0]) @ _rotation().T, at_s=0.02)
    assert np.allclose(three.amplitudes[:3], amps, rtol=1e-3)


def test_sliding_track_of_a_pure_flexion_is_an_arc():
    n = 1001
    angles = np.zeros((n, 3))
    angles[:, 0] = np.linspace(0.0, 30.0, n)          # flexion 0 -> 30 deg about x
    normal = np.tile([0.0, 0.0, 1.0], (n, 1))           # contact at the pole throughout
    rotation = femur_rotation(angles)
    track = paths.sliding_track(rotation, 0.016, 0, normal)
    assert paths.path_length(track)[-1] == pytest.approx(0.016 * math.radians(30.0), rel=1e-6)
    assert paths.path_length(paths.contact_point_on_cup(normal, 0.01605))[-1] == 0.0
    on_head = paths.contact_point_on_head(normal, rotation, 0.016)
    assert paths.path_length(on_head)[-1] == pytest.approx(0.016 * math.radians(30.0), rel=1e-6)


def test_sliding_distance_and_wear_index_of_constant_sliding():
    t = np.linspace(0.0, 2.0, 2001)
    v = np.tile([0.03, 0.04, 0.0], (t.size, 1))        # 0.05 m/s
    assert paths.sliding_distance(t, v)[-1] == pytest.approx(0.1)
    assert loads.archard_sliding_work(t, np.full(t.size, 2000.0), v) == pytest.approx(200.0)
    omega = np.tile([2.0, 0.0, 0.0], (t.size, 1))
    load = np.tile([0.0, 0.0, 1000.0], (t.size, 1))
    assert loads.ideal_sliding_work(t, load, omega, 0.016) == pytest.approx(1000 * 0.032 * 2)


def test_cup_pole_and_edge_margin():
    assert np.allclose(loads.cup_pole(45.0, 0.0), [math.sqrt(0.5), 0.0, math.sqrt(0.5)])
    assert np.allclose(loads.cup_pole(0.0, 0.0), [0.0, 0.0, 1.0])
    assert loads.cup_pole(45.0, 20.0)[1] < 0             # anteverted: the pole leans back
    pole = loads.cup_pole(45.0, 0.0)
    a, rc = 0.002, 0.016
    margin = loads.edge_margin_deg(pole[None], np.array([a]), rc, 45.0, 0.0, 170.0)
    assert margin[0] == pytest.approx(85.0 - math.degrees(a / rc))
    # at 80 deg from the pole with a 6 deg patch, a 170 deg liner is edge loading
    tilted = np.array([[math.sin(math.radians(125)), 0.0, math.cos(math.radians(125))]])
    assert loads.edge_margin_deg(tilted, np.array([rc * math.radians(6)]), rc, 45, 0, 170)[0] < 0
    assert intervals_where(np.arange(6.0), [0, 1, 1, 0, 1, 0]) == [(1.0, 2.0), (4.0, 4.0)]


def test_envelope_range_of_a_sine_is_twice_its_amplitude():
    fs = 100000
    t = np.arange(fs // 10) / fs
    lo, hi = loads.sliding_envelope(3.0 * np.sin(2 * np.pi * 2500 * t), fs, 0.005)  # crests on samples
    assert np.allclose((hi - lo)[1000:-1000], 6.0, rtol=1e-3)


# --- the self-excited verdict ---------------------------------------------------------------

def test_default_stribeck_run_squeaks_by_negative_slope(default_run):
    s = squeak_summary(default_run)
    assert s.squeaks and [p.kind for p in s.phases()] == ["squeak"] * 3
    assert {p.mechanism for p in s.phases()} == {"negative slope"}
    assert s.whole.squeak_s == pytest.approx(s.whole.sounding_s)


def test_flat_friction_rings_but_does_not_squeak():
    """static = dynamic: no negative slope, and the linear map is neutral (growth ~0.03 1/s,
    against the 10 1/s of self-excitation); the pendulum mode still rings after the start."""
    s = squeak_summary(squeaklab.simulate({"friction": {"static": 0.1, "dynamic": 0.1}}))
    assert not s.squeaks and s.whole.kind == "ringing" and s.whole.squeak_s == 0.0
    assert s.whole.sounding_s > 0.9 and s.whole.mechanism == ""


@pytest.mark.parametrize("period_s, kind", [(1.0, "silent"), (0.1, "ringing")])
def test_frictionless_runs_never_squeak(period_s, kind, frictionless_run):
    """Without friction nothing feeds the vibration: silent on the ISO cycle; on a ten times
    faster cycle the gait itself rings the undamped pendulum mode (a tone, not a squeak)."""
    run = (frictionless_run if period_s == 1.0
           else squeaklab.simulate({"friction": {"law": "none"}, "gait": {"period_s": period_s}}))
    s = squeak_summary(run)
    assert not s.squeaks and s.whole.kind == kind and s.whole.squeak_s == 0.0


def test_welch_psd_is_scipys_welch_for_frames_without_their_own_mean():
    """Tones on the frame grid (whole cycles per 20 ms frame): every frame has the signal's
    mean, so the per-frame detrend of scipy.signal.welch and our global one agree exactly."""
    from scipy.signal import welch

    from squeaklab.analysis.spectral import welch_psd

    fs = 200_000.0
    t = np.arange(int(0.3 * fs)) / fs
    x = np.column_stack([np.sin(2 * np.pi * 2500 * t), 0.3 * np.cos(2 * np.pi * 6050 * t), np.zeros_like(t)])
    freqs, psd = welch_psd(x, fs, 0.02, max_frequency_Hz=fs / 2)
    ref_f, ref = welch(x, fs=fs, nperseg=4000, axis=0)
    assert np.array_equal(freqs, ref_f)
    assert np.allclose(psd, ref.sum(axis=1), rtol=1e-9, atol=1e-12 * ref.max())
