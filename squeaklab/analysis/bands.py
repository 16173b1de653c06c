"""The frequency bands every analysis, report and sound agree on: one place for each.

Squeak fundamentals: in-vivo recordings span 400-7500 Hz (Walter et al. 2008) and dry
hip simulators 2-8 kHz (O'Dwyer Lancaster-Jones et al. 2023), so we search 300-8000 Hz.
The gait motion lives below ~20 Hz, the squeak from ~400 Hz: a high-pass at 150 Hz
separates them. Listening WAVs keep what people hear, up to 20 kHz.
"""
from __future__ import annotations

SQUEAK_F0_MIN_HZ = 300.0
SQUEAK_F0_MAX_HZ = 8000.0
GAIT_HIGHPASS_HZ = 150.0
AUDIBLE_MAX_HZ = 20_000.0
# anti-aliased content reaches this fraction of the sample rate (a 10 % guard below Nyquist)
USABLE_FRACTION_OF_RATE = 0.45


def usable_max_hz(sample_rate_Hz: float, wanted_Hz: float) -> float:
    """``wanted_Hz``, or less if the sample rate cannot carry it."""
    return min(wanted_Hz, USABLE_FRACTION_OF_RATE * sample_rate_Hz)


def squeak_f0_band(sample_rate_Hz: float) -> tuple[float, float]:
    """The squeak fundamental search band at this sample rate, Hz."""
    return SQUEAK_F0_MIN_HZ, usable_max_hz(sample_rate_Hz, SQUEAK_F0_MAX_HZ)
