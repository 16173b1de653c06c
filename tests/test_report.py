"""squeaklab analyze: the report of the default run, of a recording, and bad input."""
import json
import math
import re

import numpy as np
import pytest
import soundfile

from squeaklab.report.document import count, number, percent, si, si_range
from squeaklab.report.run_figures import RUN_FIGURES

from clirun import assert_one_line_error, run_cli
from signals import tone


@pytest.fixture(scope="module")
def default_report(tmp_path_factory, default_run):
    folder = tmp_path_factory.mktemp("report")
    run_path = default_run.save(folder / "default.npz")
    result = run_cli("analyze", run_path, "--at", "0.5", "--at", "0.7")
    assert result.exit_code == 0, result.output
    assert "squeaks yes (negative slope), dominant f0" in result.stdout
    return folder / "default-report", run_path


def test_default_report_has_every_part(default_report):
    out, _ = default_report
    assert {p.name for p in out.iterdir()} == {"report.md", "report.html", "summary.json", "figures"}
    figures = {p.name for p in (out / "figures").iterdir()}
    # a rigid stem and the Stribeck law: no stem motion, no film
    assert figures == {f"{f.key}.png" for f in RUN_FIGURES if f.key not in ("stem_motion", "lubrication")}
    page = (out / "report.html").read_text()
    assert page.count("data:image/png;base64,") == len(figures)     # self-contained


def test_html_is_rendered_with_no_markdown_left(default_report):
    out, _ = default_report
    page = (out / "report.html").read_text()
    text = re.sub(r"<[^>]+>", " ", re.sub(r'src="data:[^"]+"', "", page))
    for syntax in ("**", "|---", "![", "](figures", "\n# ", "\n- "):
        assert syntax not in text, syntax
    assert "<strong>Squeaks: yes</strong>" in page and "<table>" in page
    md = (out / "report.md").read_text()
    assert "**Squeaks: yes**" in md and "| phase |" in md


def test_report_numbers_are_written_for_people(default_report):
    out, _ = default_report
    md = (out / "report.md").read_text()
    assert not re.search(r"\d[eE][+-]\d", md)                # no 1.563e-10 or 2.61e+03
    assert "1 intervals" not in md and "0 intervals" not in md.replace("in 0 intervals", "")
    for nonsense in ("0.000", " nan", "None"):
        assert nonsense not in md, nonsense


def test_formatting_rules():
    assert si(1314.2, "Hz") == "1.31 kHz" and si(2.8e-3, "s") == "2.80 ms" and si(0, "m") == "0 m"
    assert si(1.563e-13, "m") == "0 m" and si(2610e-9, "m") == "2.61 µm" and si(999.96, "Hz") == "1.00 kHz"
    assert si_range(1637, 2964, "Hz") == "1.64–2.96 kHz" and number(0.1234) == "0.123"
    assert count(1, "interval") == "1 interval" and count(2, "interval") == "2 intervals"
    assert percent(0.99) == "99.0 %" and si(float("nan"), "Hz") == "—"


def test_default_run_squeaks_in_the_in_vivo_band_with_per_phase_numbers(default_report, default_run):
    out, _ = default_report
    summary = json.loads((out / "summary.json").read_text())
    squeak = summary["squeak"]
    assert squeak["squeaks"] is True and squeak["voiced_fraction"] >= 0.95
    phases = squeak["phases"]
    assert set(phases) == {"whole", "stance", "swing"}
    for phase in phases.values():
        assert 400.0 <= phase["f0_median_Hz"] <= 7500.0                # Walter et al. in vivo
    assert phases["stance"]["f0_median_Hz"] > 1.5 * phases["swing"]["f0_median_Hz"]   # loaded: higher
    assert len(summary["penetration_harmonics"]) == 2 and len(summary["vibration_harmonics"]) == 2
    # friction moves the contact away from the ideal (frictionless) path measurably
    paths = summary["paths"]
    assert paths["angle_from_ideal_deg"]["mean"] > 1.0
    assert paths["contact_path_length_m"] > paths["contact_path_gait_scale_length_m"] > 0.005
    # the settling impacts of the center start are counted nowhere: the peak pressure is the
    # Hertz p0 = (6 F E*^2 / (pi^3 R*^2))^(1/3) of the largest settled normal force, and the
    # settling impacts pushed harder than anything after them
    derived, fs = summary["run"]["derived"], summary["run"]["sample_rate_Hz"]
    settled_force = default_run.normal_force_N[int(round(summary["run"]["settled_from_s"] * fs)):].max()
    p0 = (6 * settled_force * derived["effective_modulus_Pa"] ** 2
          / (math.pi ** 3 * derived["effective_radius_m"] ** 2)) ** (1 / 3)
    assert summary["contact_stress"]["max_pressure_Pa"] == pytest.approx(p0, rel=1e-9)
    assert summary["penetration"]["max_force_during_settling_N"] > 1.5 * settled_force
    stick = summary["stick_slip"]
    assert stick["fractions"]["stick-slip"] > 0.9
    assert stick["alternation_to_f0_median"] == pytest.approx(1.0, abs=0.1)


def test_existing_report_is_not_overwritten(default_report):
    out, run_path = default_report
    marker = out / "mine.txt"
    marker.write_text("keep")
    result = run_cli("analyze", run_path)
    assert_one_line_error(result, "exists; pass --overwrite")
    assert marker.read_text() == "keep"


def write_wav(path, fs=48000, f0=2755.0, amplitude=0.3, seconds=1.0, subtype="PCM_24"):
    _, x, _ = tone(f0, fs, seconds, 4)
    soundfile.write(path, amplitude * x / max(np.abs(x).max(), 1e-30), fs, subtype=subtype)
    return path


def test_recording_report_finds_the_squeak(tmp_path):
    wav = write_wav(tmp_path / "squeak.wav")
    result = run_cli("analyze", wav)
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "squeak-report" / "summary.json").read_text())
    assert summary["squeak"]["squeaks"] is True
    assert summary["squeak"]["phases"]["whole"]["f0_median_Hz"] == pytest.approx(2755.0, rel=1e-3)
    assert set(summary["squeak"]["phases"]) == {"whole"}                # a recording has no gait
    assert summary["recording"]["clipped_fraction"] == 0.0
    # a recording is sounding or silent: self-excitation is judged for runs only
    assert summary["squeak"]["phases"]["whole"]["kind"] == "sounding"
    assert "sounding yes, dominant f0 2.76 kHz (a recording: self-excitation is judged for runs only)" in result.output
    report = (tmp_path / "squeak-report" / "report.md").read_text()
    assert "self-excited squeak" not in report and "of it self-excited" not in report
    assert "**Sounding: yes**" in report and "not judged" in report


def bad(tmp_path, name, content):
    path = tmp_path / name
    path.write_bytes(content)
    return path


@pytest.mark.parametrize("make, fragment", [
    (lambda p: bad(p, "empty.npz", b""), "is empty"),
    (lambda p: bad(p, "notes.txt", b"just some text"), "neither a squeaklab result"),
    (lambda p: bad(p, "fake.npz", b"PK\x03\x04garbage"), "not a readable squeaklab result"),
    (lambda p: write_wav(p / "low.wav", fs=8000, f0=1000.0), "below 16000 Hz"),
    (lambda p: write_wav(p / "silent.wav", amplitude=0.0), "is silent"),
    (lambda p: p / "missing.npz", "no such file"),
])
def test_bad_sources_are_one_line_errors(tmp_path, make, fragment):
    source = make(tmp_path)
    result = run_cli("analyze", source, "--out", tmp_path / "rep")
    assert_one_line_error(result, fragment)
    assert not (tmp_path / "rep").exists()


def test_at_outside_the_run(tmp_path, default_report):
    _, run_path = default_report
    result = run_cli("analyze", run_path, "--at", "1.7", "--out", tmp_path / "r")
    assert_one_line_error(result, "--at 1.7: outside the analyzed signal")
    assert not (tmp_path / "r").exists()


def test_summary_json_sections_are_the_typed_sections(default_report):
    import json

    from squeaklab.analysis.run_analysis import DesignMetrics, PathLengths, Wear

    summary = json.loads((default_report[0] / "summary.json").read_text())
    for key, section in (("design", DesignMetrics), ("paths", PathLengths), ("wear", Wear)):
        assert set(summary[key]) == set(section.field_names()), key


def test_the_answer_comes_before_the_figures_and_no_figures_leaves_them_out(tmp_path, default_report):
    from squeaklab.commands.analyze import analyze_source

    _, run_path = default_report
    seen = {}

    def answer(folder, line):
        seen["line"] = line
        seen["folder"] = folder
        seen["there"] = folder.exists()           # the folder appears whole, after the figures
        seen["building"] = [sorted(p.name for p in d.iterdir()) for d in tmp_path.iterdir() if d.is_dir()]

    path, line = analyze_source(run_path, tmp_path / "early", on_answer=answer)
    assert seen["line"] == line and line.startswith("squeaks yes (negative slope)")
    assert seen["folder"] == path and not seen["there"]
    assert seen["building"] == [["report.md", "summary.json"]]      # beside the target: no figure drawn yet
    assert len(list((path / "figures").iterdir())) >= 10 and (path / "report.html").is_file()

    result = run_cli("analyze", run_path, "--out", tmp_path / "plain", "--no-figures", "--quiet")
    assert result.exit_code == 0, result.output
    first, last = result.stdout.strip().splitlines()
    assert first.endswith(line) and last.endswith("(report.html, report.md, summary.json)")
    assert {p.name for p in (tmp_path / "plain").iterdir()} == {"summary.json", "report.md", "report.html"}
    assert "figures/" not in (tmp_path / "plain" / "report.md").read_text()
