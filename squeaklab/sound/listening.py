"""Listening WAVs of a run: the head vibration as sound, with a sidecar that undoes it.

The chain (every step and parameter is written to the JSON sidecar):

1. the vibration pipeline (``analysis.vibration``): the head acceleration from the
   settled contact on (the impact clicks of a start at the cup center would set the level
   and drown the squeak), zero-phase 4th-order Butterworth high-pass at 150 Hz, and its
   axes from the settled part;
2. channels: one along the principal vibration axis (default) or x, y or z (a linear
   projection, never the magnitude, which would rectify and double the frequencies); or
   two along the tangential axes (stereo); or x, y, z (three channels);
3. repeated N times, with 10 ms fades at every join so the joins do not click;
4. zero-phase 8th-order Butterworth low-pass at 20 kHz, then soxr's very-high-quality
   resampler to 48 kHz (or 44.1 kHz): aliasing far below -100 dB;
5. 10 ms raised-cosine fades at both ends;
6. scale: the peak over all channels at -1 dBFS by default, or a fixed gain in m/s^2 per
   full scale so that runs can be compared by ear; samples = acceleration / gain;
7. PCM_24 (default) or PCM_16 with TPDF dither of +-1 LSB.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .. import __version__
from ..base import files
from ..analysis.bands import AUDIBLE_MAX_HZ, GAIT_HIGHPASS_HZ, usable_max_hz
from ..base.budget import check_memory
from ..base.errors import OutputError, ParameterError, SqueaklabError

AUDIO_DIR = Path("audio_out")
FADE_S = 0.010
RATES_HZ = (48_000, 44_100)
SUBTYPES = ("PCM_24", "PCM_16")
MAX_REPEAT = 1000
WORKING_COPIES = 6       # float64 copies of the output the chain holds at once


@dataclass
class Listening:
    samples: np.ndarray           # (n,) or (n, channels), full scale = 1
    sample_rate_Hz: int
    gain_m_s2_per_full_scale: float
    axes: list[list[float]]       # unit vector of each channel, cup frame
    clipped_samples: int
    sidecar: dict

    @property
    def channels(self) -> int:
        return 1 if self.samples.ndim == 1 else self.samples.shape[1]


def _fade(n: int, fs: float) -> np.ndarray:
    m = min(n // 2, int(round(FADE_S * fs)))
    ramp = np.ones(n)
    if m > 0:
        shape = 0.5 - 0.5 * np.cos(np.pi * np.arange(m) / m)
        ramp[:m] = shape
        ramp[n - m:] = shape[::-1]
    return ramp


def resample(signal: np.ndarray, fs_in: float, fs_out: int) -> np.ndarray:
    """Low-pass at 20 kHz (zero phase), then soxr VHQ resampling to ``fs_out``; (n,) or
    (n, channels)."""
    import soxr

    from ..analysis.filters import butterworth

    x = np.asarray(signal, dtype=float)
    cutoff = usable_max_hz(fs_out, AUDIBLE_MAX_HZ)
    if cutoff < 0.5 * fs_in:
        x = butterworth(x, fs_in, cutoff, "lowpass", order=8, pad_periods=10)
    return soxr.resample(x, fs_in, fs_out, quality="VHQ")


def _check(axis, repeat, rate, gain, peak_dbfs):
    from ..analysis.vibration import CHANNEL_LAYOUTS
    from ..inputs.config import INT, argument

    argument("axis", axis, choices=tuple(CHANNEL_LAYOUTS))
    argument("rate", rate, choices=RATES_HZ)
    argument("repeat", repeat, INT, 1, MAX_REPEAT)
    if gain is not None and not (isinstance(gain, (int, float)) and math.isfinite(gain) and gain > 0):
        raise ParameterError("gain_m_s2_per_full_scale", gain, "must be a finite number > 0 (m/s² per full scale)")
    argument("peak_dbfs", peak_dbfs, low=-60.0, high=0.0, unit="dBFS")


def listening_signal(run, *, axis="principal", repeat: int = 1, rate: int = 48_000,
                     gain_m_s2_per_full_scale: float | None = None, peak_dbfs: float = -1.0,
                     source: str = "", budget_MiB: float = 0.0, body: str = "head") -> Listening:
    """The processed sound of a run (see the module docstring), full scale = 1.

    Parameters
    ----------
    run : Result
    axis : {"principal", "x", "y", "z", "tangential", "xyz"}
        One channel along the principal vibration axis or x, y, z; two in the contact plane;
        three.
    repeat : int
        Play the run this many times back to back (1 to 100).
    rate : {48000, 44100}
        Sample rate of the sound, Hz.
    gain_m_s2_per_full_scale : float, optional
        A fixed scale (m/s² per full scale) to compare runs by ear; default: the peak at
        ``peak_dbfs``.
    peak_dbfs : float
        Peak level when no gain is given, dBFS (-60 to 0).
    source : str
        Recorded in the sidecar.
    budget_MiB : float
        Memory the sound may take; 0 = half of this machine's memory.
    body : {"head", "stem"}
        Whose acceleration to sonify: the head's, or (with a compliant stem) the stem body's,
        the part that radiates sound in a patient.

    Returns
    -------
    Listening
        ``samples`` (N, channels) at full scale 1, ``gain_m_s2_per_full_scale``, the axes,
        the number of clipped samples and the sidecar (every processing step).
    """
    from ..analysis.vibration import SETTLE_HOLD_S, vibration_of_run

    _check(axis, repeat, rate, gain_m_s2_per_full_scale, peak_dbfs)
    vib = vibration_of_run(run, body=body)
    signal, axes = vib.channels(axis)
    fs_run = vib.sample_rate_Hz
    seconds = repeat * signal.shape[0] / fs_run
    check_memory(WORKING_COPIES * 8 * signal.shape[1] * seconds * max(fs_run, rate),
                 f"a {seconds:.4g} s WAV with {signal.shape[1]} channel(s)", budget_MiB,
                 "play it fewer times (repeat)")
    one = signal * _fade(signal.shape[0], fs_run)[:, None] if repeat > 1 else signal
    sound = resample(np.tile(one, (repeat, 1)), fs_run, rate)
    sound *= _fade(sound.shape[0], rate)[:, None]
    peak = float(np.abs(sound).max())
    if gain_m_s2_per_full_scale is None:
        gain = peak / 10 ** (peak_dbfs / 20) if peak > 0 else 1.0
        scale_rule = f"peak at {peak_dbfs:g} dBFS"
    else:
        gain = float(gain_m_s2_per_full_scale)
        scale_rule = "fixed gain"
    samples = sound / gain
    clipped = int(np.sum(np.abs(samples) > 1.0))
    samples = np.clip(samples, -1.0, 1.0)
    if samples.shape[1] == 1:
        samples = samples[:, 0]
    sidecar = {
        "squeaklab_version": __version__,
        "source_run": source,
        "source_duration_s": run.metadata["duration_s"],
        "body": body, "channels": axis, "channel_axes": axes.tolist(),
        "processing": [
            {"step": "trim", "start_s": vib.start_s,
             "why": f"starts at the settled contact (first onset followed by {1e3 * SETTLE_HOLD_S:g} ms of contact)"},
            {"step": "highpass", "kind": "Butterworth, zero phase", "order": 4, "cutoff_Hz": GAIT_HIGHPASS_HZ},
            {"step": "project", "onto": axis, "vectors": axes.tolist()},
            {"step": "repeat", "times": repeat, "join_fades_s": FADE_S if repeat > 1 else 0.0},
            {"step": "lowpass", "kind": "Butterworth, zero phase", "order": 8,
             "cutoff_Hz": usable_max_hz(rate, AUDIBLE_MAX_HZ)},
            {"step": "resample", "library": "soxr", "quality": "VHQ", "from_Hz": fs_run, "to_Hz": rate},
            {"step": "fade", "kind": "raised cosine", "length_s": FADE_S},
            {"step": "scale", "rule": scale_rule, "gain_m_s2_per_full_scale": gain},
        ],
        "gain_m_s2_per_full_scale": gain,
        "to_m_s2": "acceleration (m/s²) = sample value (full scale = 1) × gain_m_s2_per_full_scale",
        "sample_rate_Hz": rate,
        "clipped_samples": clipped,
    }
    return Listening(samples, rate, gain, axes.tolist(), clipped, sidecar)


def default_wav_path(source: str | Path, body: str = "head") -> Path:
    """``audio_out/<run>.wav`` for the head, ``audio_out/<run>-stem.wav`` for the stem."""
    suffix = "" if body == "head" else f"-{body}"
    return AUDIO_DIR / f"{Path(source).stem}{suffix}.wav"


def check_wav_target(out: Path, overwrite: bool, inputs=()) -> None:
    """Refuse a WAV name that is not .wav, is an input, or exists (or its sidecar does);
    ``audio_out/`` itself is made when written."""
    out = Path(out)
    if out.suffix.lower() != ".wav":
        raise OutputError(out, "must end in .wav")
    if out.parent == AUDIO_DIR and not AUDIO_DIR.exists():
        return                      # nothing can exist in a folder that is not there yet
    files.check_output(out, overwrite=overwrite, inputs=inputs, suffixes=(".wav",))
    files.check_output(out.with_suffix(".json"), overwrite=overwrite, inputs=inputs)


def write_wav(listening: Listening, out: str | Path, *, subtype: str = "PCM_24",
              overwrite: bool = False, seed: int = 0, inputs=()) -> tuple[Path, Path]:
    """Write the WAV and its ``.json`` sidecar, both or neither. PCM_16 gets TPDF dither."""
    import soundfile

    if subtype not in SUBTYPES:
        raise ParameterError("subtype", subtype, f"must be one of {', '.join(SUBTYPES)}")
    out = Path(out)
    if out.parent == AUDIO_DIR and not AUDIO_DIR.exists():
        AUDIO_DIR.mkdir(parents=True, exist_ok=True)
    check_wav_target(out, overwrite, inputs)
    sidecar_path = out.with_suffix(".json")
    sidecar = dict(listening.sidecar, subtype=subtype, file=out.name)
    if subtype == "PCM_16":
        rng = np.random.default_rng(seed)
        lsb = 1.0 / 32768.0
        tpdf = (rng.random(listening.samples.shape) - rng.random(listening.samples.shape)) * lsb
        data = np.clip(np.round((listening.samples + tpdf) * 32767.0), -32768, 32767).astype(np.int16)
        sidecar["dither"] = {"kind": "TPDF", "peak_LSB": 1, "seed": seed}
    else:
        data = listening.samples
        sidecar["dither"] = None
    text = files.to_json(sidecar).encode()
    files.write_files([
        (out, lambda fh: soundfile.write(fh, data, listening.sample_rate_Hz, subtype=subtype,
                                         format="WAV")),
        (sidecar_path, lambda fh: fh.write(text))], overwrite=overwrite)
    return out, sidecar_path


MIN_LISTENING_RUN_S = 0.1    # settling takes ~3 ms; the vibration pipeline needs 50 ms after it


def check_listenable(duration_s: float) -> None:
    """Refuse, before simulating, a run too short to make a listening WAV of."""
    if duration_s < MIN_LISTENING_RUN_S:
        raise SqueaklabError(f"a {duration_s:g} s run is too short to listen to; it needs at least "
                             f"{MIN_LISTENING_RUN_S:g} s (gait.cycles x gait.period_s)")


def write_listening(run, source: str | Path, out: str | Path | None = None, *, axis: str = "principal",
                    repeat: int = 1, rate: int = 48_000, gain_m_s2_per_full_scale: float | None = None,
                    pcm16: bool = False, overwrite: bool = False, inputs=(), body: str = "head"):
    """The listening WAV of ``run`` (read from ``source``) and its sidecar.

    Parameters
    ----------
    run : Result
    source : path
        The run's file: names the default WAV (``audio_out/<stem>.wav``) and the sidecar's source.
    out : path, optional
        The WAV to write instead (a folder gets the default name inside).
    axis, repeat, rate, gain_m_s2_per_full_scale, body
        As for ``listening_signal``.
    pcm16 : bool
        16-bit with TPDF dither instead of 24-bit.

    Returns
    -------
    (Listening, wav path, sidecar path)
    """
    default = default_wav_path(source, body)
    target = default if out is None else files.output_path(out, default.name)
    listening = listening_signal(run, axis=axis, repeat=repeat, rate=rate,
                                 gain_m_s2_per_full_scale=gain_m_s2_per_full_scale, source=str(source),
                                 body=body)
    wav_path, sidecar = write_wav(listening, target, subtype="PCM_16" if pcm16 else "PCM_24",
                                  overwrite=overwrite, inputs=[source, *inputs])
    return listening, wav_path, sidecar


def read_back_m_s2(wav_path: str | Path) -> tuple[np.ndarray, int]:
    """A listening WAV back in m/s², through its sidecar's gain."""
    import soundfile

    wav_path = Path(wav_path)
    sidecar_path = wav_path.with_suffix(".json")
    if not sidecar_path.is_file():
        raise SqueaklabError(f"{str(wav_path)!r}: no sidecar {sidecar_path.name} beside it")
    sidecar = json.loads(sidecar_path.read_text())
    samples, rate = soundfile.read(str(wav_path), dtype="float64")
    return samples * sidecar["gain_m_s2_per_full_scale"], rate
