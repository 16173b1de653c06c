"""Edge loading (issue 36): what the model says about ISO 14242-4 against ISO 14242-1, with nothing tuned.

    python benchmarks/edge_loading.py [--cycles N] [--quick]

Prints three tables (docs/model.md, "The rim", holds them as measured):

1. ISO 14242-1 walking against the ISO 14242-4 microseparation preset, dry and in 25 % serum (the
   lubricated law), with the default beam stem: does it squeak, at what dominant pitch, for how long
   (per cycle) in edge contact, how long of its squeak is in edge contact, and the peak edge
   pressure beside the seat's; each case's simulate CPU time.
2. The rig's separation against the swing-phase load and the mismatch (statics, ``rim_rest``), with
   the dynamic run's mean swing separation for the default mismatch (frictionless, damped).
3. ISO 14242-1 at zero separation over the cup inclination: where the walking load first puts the
   seat's patch on the rim (smallest margin) and the edge into the contact.
``--quick`` runs one case per table (a smoke test of the script).
"""
from __future__ import annotations

import argparse
import math
import time

import numpy as np

import squeaklab
from squeaklab.analysis.run_analysis import design_metrics
from squeaklab.analysis.squeak import analyze_run_squeak
from squeaklab.analysis.vibration import vibration_of_run
from squeaklab.inputs.config import resolve_config
from squeaklab.inputs.rim import rim_rest

BEAM = ["stem.model=beam"]
LUBRICANTS = {"dry": ["friction.law=lubricated", "friction.lubricant=dry"],
              "25 % serum": ["friction.law=lubricated", "friction.lubricant=serum-25"]}
GAITS = {"ISO 14242-1": ["gait.preset=iso14242-1"], "ISO 14242-4": ["gait.preset=iso14242-4"]}


def _case(overrides: list[str]) -> dict:
    start = time.process_time()
    run = squeaklab.simulate(overrides=overrides)
    cpu = time.process_time() - start
    vibration = vibration_of_run(run)
    summary = analyze_run_squeak(run, vibration).summary
    metrics = design_metrics(run, vibration, squeak_summary=summary)
    row = summary.row()
    return {"squeaks": row.squeaks, "mechanism": row.mechanism, "f0_kHz": row.f0_dominant_Hz / 1e3,
            "edge_s": metrics.edge_contact_s, "squeak_edge_s": metrics.squeak_in_edge_contact_s,
            "edge_GPa": metrics.max_edge_pressure_Pa / 1e9, "seat_MPa": _seat_pressure_MPa(run, vibration),
            "cpu_s": cpu}


def _seat_pressure_MPa(run, vibration) -> float:
    """The seat's peak Hertz pressure where the edge carries nothing, over the settled contact."""
    s = vibration.start_index
    share = run.arrays.get("edge_force_share", np.zeros(run.time_s.shape))[s:]
    pressure = run.contact_pressure_Pa[s:]
    return float(pressure[share == 0.0].max()) / 1e6


def iso_table(cycles: int, quick: bool) -> None:
    print("1. ISO 14242-1 against ISO 14242-4, beam stem (the default drawing), "
          f"{cycles} cycle(s), settled contact, per cycle")
    print(f"{'gait':12s} {'lubricant':11s} {'squeaks':8s} {'mechanism':15s} {'f0 kHz':>7s} {'edge s':>7s} "
          f"{'squeak on edge s':>16s} {'edge GPa':>9s} {'seat MPa':>9s} {'CPU s':>6s}")
    for gait, gait_keys in GAITS.items():
        for lubricant, keys in LUBRICANTS.items():
            if quick and (gait, lubricant) != ("ISO 14242-4", "dry"):
                continue
            r = _case(BEAM + gait_keys + keys + [f"gait.cycles={cycles}"])
            f0 = f"{r['f0_kHz']:7.2f}" if r["squeaks"] else f"{'-':>7s}"
            print(f"{gait:12s} {lubricant:11s} {'yes' if r['squeaks'] else 'no':8s} {r['mechanism'] or '-':15s} "
                  f"{f0} {r['edge_s']:7.3f} {r['squeak_edge_s']:16.3f} {r['edge_GPa']:9.2f} "
                  f"{r['seat_MPa']:9.0f} {r['cpu_s']:6.1f}", flush=True)


def separation_table(quick: bool) -> None:
    print("\n2. The rig's rest on the edge in swing (statics, frictionless): lateral separation, mm")
    swing_loads = [70.0] if quick else [50.0, 70.0, 100.0, 150.0, 250.0, 450.0]
    mismatches_mm = [0.5] if quick else [0.25, 0.5, 1.0, 2.0, 4.0]
    print(f"{'swing load N':>12s} " + " ".join(f"{'d ' + format(m, 'g') + ' mm':>9s}" for m in mismatches_mm))
    direction = np.array([math.sin(math.radians(15.0)), 0.0, math.cos(math.radians(15.0))])
    for load in swing_loads:
        cells = []
        for mismatch in mismatches_mm:
            cfg = resolve_config(overrides=["gait.preset=iso14242-4", f"gait.mismatch_m={mismatch * 1e-3}"])
            _, separation, _ = rim_rest(cfg, load * direction)
            text = "seated" if separation == 0.0 else "over rim" if separation == math.inf else ""
            cells.append(f"{text:>9s}" if text else f"{separation * 1e3:9.3f}")
        print(f"{load:12.0f} " + " ".join(cells), flush=True)
    run = squeaklab.simulate(overrides=["gait.preset=iso14242-4", "friction.law=none", "gait.gravity_m_s2=0",
                                        "support.damping_N_s_m=300"])
    window = (run.time_s >= 0.8) & (run.time_s < 0.95)
    print(f"the run (default keys, 70 N, frictionless, support damping 300 N s/m): mean lateral separation "
          f"{-run.position_m[window, 0].mean() * 1e3:.4f} mm over 0.80-0.95 s")


def inclination_table(quick: bool) -> None:
    print("\n3. ISO 14242-1 at zero separation over the cup inclination (hemispherical liner, default stem)")
    print(f"{'inclination deg':>15s} {'min margin deg':>15s} {'edge s':>8s} {'edge GPa':>9s}")
    for inclination in ([75.0] if quick else [45.0, 55.0, 60.0, 65.0, 70.0, 75.0, 80.0, 85.0]):
        run = squeaklab.simulate(overrides=[f"implant.cup_inclination_deg={inclination}"])
        metrics = design_metrics(run, vibration_of_run(run))
        print(f"{inclination:15.0f} {metrics.min_edge_margin_deg:15.1f} {metrics.edge_contact_s:8.3f} "
              f"{metrics.max_edge_pressure_Pa / 1e9:9.2f}", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--cycles", type=int, default=2, help="gait cycles per case of table 1 (default 2)")
    parser.add_argument("--quick", action="store_true", help="one case per table")
    args = parser.parse_args()
    iso_table(args.cycles, args.quick)
    separation_table(args.quick)
    inclination_table(args.quick)


if __name__ == "__main__":
    main()
