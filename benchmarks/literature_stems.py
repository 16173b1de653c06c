"""The beam stem against the literature's pitches and onsets (docs/model.md, "A structure behind
the head"). Prints a table; asserts nothing. Nothing here is tuned: every parameter is a default
(cited in docs/model.md) or one of the stems' drawings below.

    python benchmarks/literature_stems.py

Per stem: the linear onset under Coulomb friction (``critical_friction``: the friction.dynamic at
which the first mode turns self-excited over the gait, its pitch and mechanism), and a full cycle
in the time domain at the seed's Stribeck friction (its squeak's median stance and swing pitch).

Literature (32 mm heads): simulator 2755 Hz and FE 2790 Hz (potted stem), FE with bone and soft
tissue 1759 Hz, patients 1521 Hz [Piriou 2016 / Ouenzerfi 2016]; simulator onsets 0.29 (long
titanium), 0.32 (long cobalt-chrome), 0.39 (short titanium) [Fan 2013].
"""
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
    print(f"{'stem':28s} {'Coulomb onset':>13s} {'at kHz':>7s} {'mechanism':>14s}   "
          f"{'Stribeck squeak':>15s} {'stance kHz':>10s} {'swing kHz':>9s} {'s':>5s}")
    for label, overrides in STEMS.items():
        base = ["stem.model=beam", *overrides]
        start = time.perf_counter()
        onset = critical_friction(overrides=base + ["friction.law=coulomb"], search=(0.02, 0.8))
        run = squeaklab.simulate(overrides=base)
        row = squeaklab.squeak_summary(run).row().as_dict()
        print(f"{label:28s} {onset.value if onset.value is not None else float('nan'):13.3f} "
              f"{_khz(onset.frequency_Hz):>7s} {onset.mechanism or '-':>14s}   {row['kind']:>15s} "
              f"{_khz(row['f0_stance_Hz']):>10s} {_khz(row['f0_swing_Hz']):>9s} "
              f"{time.perf_counter() - start:5.1f}", flush=True)


if __name__ == "__main__":
    main()
