"""The beam stem against the literature's pitches and onsets (docs/model.md, "A structure behind
the head"). Prints a table; asserts nothing. Nothing here is tuned: every parameter is a default
(cited in docs/model.md) or one of the stems' drawings below.

    python benchmarks/literature_stems.py [--set KEY=VALUE ...] [--no-onset]

``--set`` adds a setting to every stem's run (e.g. ``solver.step_control=pi``, to compare step
controls); ``--no-onset`` leaves out the linear onset, for a comparison of the time domain alone.

Per stem: the linear onset under Coulomb friction (``critical_friction``: the friction.dynamic at
which the first mode turns self-excited over the gait, its pitch and mechanism), and a full cycle
in the time domain at the seed's Stribeck friction (its squeak's median stance and swing pitch).

Literature (32 mm heads): simulator 2755 Hz and FE 2790 Hz (potted stem), FE with bone and soft
tissue 1759 Hz, patients 1521 Hz [Piriou 2016 / Ouenzerfi 2016]; simulator onsets 0.29 (long
titanium), 0.32 (long cobalt-chrome), 0.39 (short titanium) [Fan 2013].
"""
import argparse
import time

import squeaklab
from squeaklab.linear.stability import critical_friction

# a short stem: 90 mm of shaft instead of the default 130 mm (our reading of "short" in Fan 2013)
STEMS = {
    "potted, long titanium": ["stem.support=clamped"],
    "potted, long cobalt-chrome": ["stem.support=clamped", "stem.material=cobalt_chrome"],
    "potted, short titanium": ["stem.support=clamped", "stem.shaft_length_m=0.09"],
    "in bone, long titanium": [],
    "in bone + soft tissue": ["stem.tissue_stiffness_N_m=1e5", "stem.tissue_damping_N_s_m=450"],
}


def _khz(value) -> str:
    return "-" if value is None or value != value else f"{value / 1e3:.2f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--no-onset", action="store_true")
    args = parser.parse_args()
    print(f"{'stem':28s} {'Coulomb onset':>13s} {'at kHz':>7s} {'mechanism':>14s}   "
          f"{'Stribeck squeak':>15s} {'stance kHz':>10s} {'swing kHz':>9s} {'dominant kHz':>12s} "
          f"{'steps':>9s} {'rejected':>8s} {'s':>5s}")
    for label, overrides in STEMS.items():
        base = ["stem.model=beam", *overrides]
        start = time.perf_counter()
        onset = (None if args.no_onset
                 else critical_friction(overrides=base + ["friction.law=coulomb"], search=(0.02, 0.8)))
        run = squeaklab.simulate(overrides=base + args.set)
        summary = squeaklab.squeak_summary(run)
        row = summary.row().as_dict()
        md = run.metadata
        onset_value = onset.value if onset is not None and onset.value is not None else float("nan")
        print(f"{label:28s} {onset_value:13.3f} {_khz(onset.frequency_Hz if onset else None):>7s} "
              f"{(onset.mechanism if onset else None) or '-':>14s}   {row['kind']:>15s} "
              f"{_khz(row['f0_stance_Hz']):>10s} {_khz(row['f0_swing_Hz']):>9s} "
              f"{_khz(summary.whole.f0_dominant_Hz if summary.whole.sounds else None):>12s} "
              f"{md['accepted_steps']:9,d} {md['rejected_steps']:8,d} {time.perf_counter() - start:5.1f}", flush=True)


if __name__ == "__main__":
    main()
