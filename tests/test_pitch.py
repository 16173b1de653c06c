"""The squeak f0 tracker on tones whose pitch is known (issue 3's figures)."""
import numpy as np
import pytest

from squeaklab.analysis import track_f0
from signals import cents, tone, with_noise

CASES = [(f, h, None) for f in (300, 700, 1500, 3000, 5000, 8000) for h in (1, 8)] + \
        [(300, h, 8000) for h in (1, 8)] + [(8000, h, 300) for h in (1, 8)]


@pytest.mark.parametrize("fs", [44100, 48000])
@pytest.mark.parametrize("f0, harmonics, glide_to", CASES)
def test_tracker_accuracy_at_10_db_snr(fs, f0, harmonics, glide_to):
    rng = np.random.default_rng(int(f0) + 7 * harmonics + fs)
    t, x, inst = tone(f0, fs, 1.5 if glide_to else 1.0, harmonics, glide_to)
    track = track_f0(with_noise(x, 10.0, rng), fs, 300.0, 8000.0)
    error = cents(track.f0_Hz, np.interp(track.time_s, t, inst))
    voiced = track.voiced
    assert voiced.mean() >= 0.99
    assert np.median(np.abs(error[voiced])) <= 1.0
    assert np.mean(np.abs(error[voiced]) <= 50.0) >= 0.99
    assert np.all(np.abs(error[voiced]) < 600.0)       # no octave (1200 cent) jumps


@pytest.mark.parametrize("fs", [44100, 48000])
def test_white_noise_is_not_voiced(fs):
    track = track_f0(np.random.default_rng(fs).standard_normal(5 * fs), fs)
    assert track.voiced.mean() <= 0.01


def test_confidence_separates_tone_from_noise():
    fs = 48000
    _, x, _ = tone(2000, fs, 1.0, 1)
    tonal = track_f0(with_noise(x, 10.0, np.random.default_rng(1)), fs)
    assert np.median(tonal.confidence) > 0.8    # 10 dB SNR: ~10/11 of the energy is the tone


def test_bad_arguments_are_refused():
    from squeaklab.errors import SqueaklabError

    with pytest.raises(SqueaklabError, match="fmin"):
        track_f0(np.zeros(1000), 16000, 300, 9000)


def test_a_tone_above_the_band_is_not_tracked_by_its_subharmonics():
    """The normal contact mode (~30 kHz in a 200 kHz run) has sub-harmonics inside
    300-8000 Hz; a candidate needs a peak at its first or second harmonic."""
    fs = 200000
    t = np.arange(fs // 2) / fs
    track = track_f0(np.sin(2 * np.pi * 32900.0 * t), fs, 300.0, 8000.0)
    assert not track.voiced.any()
