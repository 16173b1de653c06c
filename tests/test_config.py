"""Config: defaults, overrides and the one-line errors."""
import tomllib

import pytest

from squeaklab.config import FIELDS, default_config_toml, parse_override, resolve_config
from squeaklab.errors import ConfigError


def test_printed_default_config_is_the_default():
    assert resolve_config(tomllib.loads(default_config_toml())) == resolve_config()
    text = default_config_toml()
    for name, field in FIELDS.items():
        assert f"{field.key} =" in text, name


def test_material_preset_fills_properties_unless_overridden():
    alumina = resolve_config({"implant": {"material": "biolox-forte"}})["implant"]
    assert (alumina["youngs_modulus_Pa"], alumina["density_kg_m3"]) == (380e9, 3970.0)
    own = resolve_config(overrides=["implant.youngs_modulus_Pa=300e9"])["implant"]
    assert own["youngs_modulus_Pa"] == 300e9 and own["poisson_ratio"] == 0.23


def test_overrides_parse_as_toml_values_or_bare_strings():
    assert parse_override("friction.static=0.3") == ("friction.static", 0.3)
    assert parse_override("gait.preset=walking") == ("gait.preset", "walking")
    assert parse_override("gait.cycles = 3") == ("gait.cycles", 3)
    cfg = resolve_config(overrides=["gait.cycles=2", "friction.law=coulomb"])
    assert cfg["gait"]["cycles"] == 2 and cfg["friction"]["law"] == "coulomb"


@pytest.mark.parametrize("override, fragment", [
    ("implant.head_radius=0.016", "did you mean implant.head_radius_m?"),
    ("implant.head_radius_m=-0.01", "must be > 0 m"),
    ("implant.head_radius_m=abc", "must be a number"),
    ("implant.radial_clearance_m=0", "must be > 0 m"),
    ("implant.radial_clearance_m=0.02", "must be smaller than implant.head_radius_m"),
    ("implant.poisson_ratio=0.5", "must be in (-1, 0.5)"),
    ("implant.poisson_ratio=-1", "must be in (-1, 0.5)"),
    ("implant.youngs_modulus_Pa=0", "must be > 0 Pa"),
    ("implant.material=zirconia", "must be one of"),
    ("contact.restitution=0", "must be in (0, 1]"),
    ("contact.restitution=1.2", "must be in (0, 1]"),
    ("contact.model=hunt", "did you mean 'hunt-crossley'"),
    ("friction.static=-0.1", "must be >= 0"),
    ("friction.dynamic=-0.1", "must be >= 0"),
    ("friction.v0_m_s=0", "must be > 0 m/s"),
    ("friction.xi_s_m=-1", "must be >= 0 s/m"),
    ("solver.rtol=1e-13", "must be in [1e-12, 1e-2]"),
    ("solver.rtol=0.1", "must be in [1e-12, 1e-2]"),
    ("gait.cycles=0", "must be a whole number >= 1"),
    ("gait.cycles=1.5", "must be a whole number"),
    ("solver.sample_rate_Hz=20000", "must be >= 40000 Hz"),
    ("solver.sample_rate_Hz=true", "must be a number"),
    ("nosection.key=1", "unknown config key"),
    ("gait.period_s", "must look like section.key=value"),
])
def test_bad_values_name_field_value_and_what_is_allowed(override, fragment):
    with pytest.raises(ConfigError) as caught:
        resolve_config(overrides=[override])
    text = str(caught.value)
    assert fragment in text and "\n" not in text
    name = override.split("=")[0]
    assert name in text


def test_unknown_section_in_a_file(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text("[implnat]\nhead_radius_m = 0.016\n")
    with pytest.raises(ConfigError, match=r"did you mean \[implant\]"):
        resolve_config(path)
    path.write_text("[implant\n")
    with pytest.raises(ConfigError, match="not valid TOML"):
        resolve_config(path)
