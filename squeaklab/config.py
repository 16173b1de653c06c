"""The simulation config: one schema drives validation, defaults and ``squeaklab config``.

A config is a nested dict ``{section: {key: value}}`` with unit-suffixed keys in SI units.
``resolve_config`` takes a TOML path, a (partial) dict or nothing, plus ``section.key=value``
overrides, and returns the complete, validated dict; every error is a ``ConfigError``
whose message names the field, the value and what is allowed.
"""
from __future__ import annotations

import difflib
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Mapping

from .errors import ConfigError
from .materials import MATERIALS

FLOAT, INT, STR = "number", "whole number", "string"


@dataclass(frozen=True)
class Field:
    section: str
    key: str
    kind: str
    default: Any                     # None: derived (from the material, or not used)
    doc: str
    check: Callable[[Any], bool] | None = None
    allowed: str = ""
    choices: tuple[str, ...] = ()

    @property
    def name(self) -> str:
        return f"{self.section}.{self.key}"


def _positive(v): return v > 0
def _non_negative(v): return v >= 0


CONTACT_MODELS = ("lankarani-nikravesh", "hertz", "hunt-crossley", "flores")
FRICTION_LAWS = ("stribeck", "coulomb", "none")
GAIT_PRESETS = ("iso14242-1", "walking")

SCHEMA: tuple[Field, ...] = (
    # [implant]
    Field("implant", "head_radius_m", FLOAT, 0.016, "femoral head radius R_b (32 mm head)",
          _positive, "must be > 0 m"),
    Field("implant", "radial_clearance_m", FLOAT, 50e-6, "radial clearance c = R_c - R_b",
          _positive, "must be > 0 m and smaller than implant.head_radius_m"),
    Field("implant", "material", STR, "biolox-delta", "ceramic of head and liner",
          choices=tuple(MATERIALS)),
    Field("implant", "youngs_modulus_Pa", FLOAT, None, "Young's modulus E (default: the material's)",
          _positive, "must be > 0 Pa"),
    Field("implant", "poisson_ratio", FLOAT, None, "Poisson's ratio nu (default: the material's)",
          lambda v: -1.0 < v < 0.5, "must be in (-1, 0.5)"),
    Field("implant", "density_kg_m3", FLOAT, None, "density rho (default: the material's)",
          _positive, "must be > 0 kg/m3"),
    Field("implant", "head_mass_kg", FLOAT, None,
          "mass of the moving head (default: a solid ceramic sphere of radius R_b)",
          _positive, "must be > 0 kg"),
    Field("implant", "cup_inclination_deg", FLOAT, 45.0, "radiographic cup inclination",
          lambda v: 0.0 <= v <= 90.0, "must be in [0, 90] deg"),
    Field("implant", "cup_anteversion_deg", FLOAT, 0.0, "radiographic cup anteversion",
          lambda v: -45.0 <= v <= 45.0, "must be in [-45, 45] deg"),
    Field("implant", "cup_coverage_deg", FLOAT, 180.0,
          "liner coverage angle (180 = full hemisphere)",
          lambda v: 90.0 < v <= 180.0, "must be in (90, 180] deg"),
    # [contact]
    Field("contact", "model", STR, "lankarani-nikravesh", "normal contact force law",
          choices=CONTACT_MODELS),
    Field("contact", "restitution", FLOAT, 0.9, "coefficient of restitution c_e",
          lambda v: 0.0 < v <= 1.0, "must be in (0, 1]"),
    Field("contact", "impact_velocity_floor_m_s", FLOAT, 0.01,
          "smallest delta-dot(-) a contact may start with; keeps grazing contacts from "
          "becoming heavily over-damped and stiff", _positive, "must be > 0 m/s"),
    Field("contact", "reference_impact_velocity_m_s", FLOAT, 0.5,
          "delta-dot(-) used when the run starts already in contact (solver.initial_state "
          "= 'equilibrium'); 0.5 m/s is the impact speed of a default start at the centre",
          _positive, "must be > 0 m/s"),
    # [friction]
    Field("friction", "law", STR, "stribeck", "friction law (stribeck: eq. 22)",
          choices=FRICTION_LAWS),
    Field("friction", "static", FLOAT, 0.15, "peak (static) friction coefficient c_f",
          _non_negative, "must be >= 0"),
    Field("friction", "dynamic", FLOAT, 0.10,
          "sliding friction coefficient c_d; also the coefficient of the coulomb law",
          _non_negative, "must be >= 0"),
    Field("friction", "v0_m_s", FLOAT, 1e-4,
          "sliding speed at which friction reaches its peak (our choice; not in the seed)",
          _positive, "must be > 0 m/s"),
    Field("friction", "xi_s_m", FLOAT, 50.0,
          "Stribeck decay rate xi (our choice; not in the seed)", _non_negative, "must be >= 0 s/m"),
    # [gait]
    Field("gait", "preset", STR, "iso14242-1", "embedded gait cycle", choices=GAIT_PRESETS),
    Field("gait", "file", STR, "",
          "gait CSV (time_s, load_x_N, load_y_N, load_z_N, flexion_deg, abduction_deg, "
          "rotation_deg); when set it replaces the preset"),
    Field("gait", "cycles", INT, 1, "gait cycles run back to back", lambda v: v >= 1,
          "must be a whole number >= 1"),
    Field("gait", "period_s", FLOAT, 1.0, "duration of one gait cycle", _positive, "must be > 0 s"),
    Field("gait", "body_weight_N", FLOAT, 750.0, "body weight that scales the walking preset",
          _positive, "must be > 0 N"),
    Field("gait", "load_frame", STR, "auto",
          "frame the load is given in: cup (fixed, as on a hip simulator), femur (turns with "
          "the femur, as telemetric data), auto (the preset's own; a file must say)",
          choices=("auto", "cup", "femur")),
    Field("gait", "rotation_model", STR, "cardan",
          "head angular velocity: cardan (vee(R' R^T) of the x-y'-z'' Cardan sequence) or "
          "rates (the seed's angle rates as components)", choices=("cardan", "rates")),
    Field("gait", "gravity_m_s2", FLOAT, 9.81, "gravity along -z of the pelvis frame",
          _non_negative, "must be >= 0 m/s2"),
    # [solver]
    Field("solver", "rtol", FLOAT, 1e-6, "relative error tolerance of RKF45",
          lambda v: 1e-12 <= v <= 1e-2, "must be in [1e-12, 1e-2]"),
    Field("solver", "atol_position_m", FLOAT, 1e-10, "absolute tolerance on head position",
          _positive, "must be > 0 m"),
    Field("solver", "atol_velocity_m_s", FLOAT, 1e-6, "absolute tolerance on head velocity",
          _positive, "must be > 0 m/s"),
    Field("solver", "sample_rate_Hz", FLOAT, 200_000.0,
          "output sample rate (dense output, not zero-order hold)",
          lambda v: v >= 40_000, "must be >= 40000 Hz"),
    Field("solver", "max_step_s", FLOAT, 1e-4, "largest step the integrator may take",
          _positive, "must be > 0 s"),
    Field("solver", "max_steps", INT, 100_000_000, "accepted-step budget for the whole run",
          lambda v: v >= 1, "must be a whole number >= 1"),
    Field("solver", "initial_state", STR, "centre",
          "centre: head at rest at the cup centre (the first contact is a real impact); "
          "equilibrium: at rest at its static penetration under the initial load",
          choices=("centre", "equilibrium")),
)

FIELDS: dict[str, Field] = {f.name: f for f in SCHEMA}
SECTIONS: tuple[str, ...] = tuple(dict.fromkeys(f.section for f in SCHEMA))


def _suggest(name: str) -> str:
    close = difflib.get_close_matches(name, list(FIELDS), n=1, cutoff=0.5)
    return f"; did you mean {close[0]}?" if close else ""


def _coerce(field: Field, value):
    if field.kind == FLOAT:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(field.name, value, f"must be a number ({field.allowed or 'float'})")
        value = float(value)
        if not math.isfinite(value):
            raise ConfigError(field.name, value, "must be a finite number")
    elif field.kind == INT:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(field.name, value, f"must be a whole number ({field.allowed})")
    elif not isinstance(value, str):
        raise ConfigError(field.name, value, "must be a string")
    if field.choices and value not in field.choices:
        close = ([c for c in field.choices if c.startswith(str(value))]
                 or difflib.get_close_matches(str(value), field.choices, n=1))
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ConfigError(field.name, value, f"must be one of {', '.join(field.choices)}{hint}")
    if field.check is not None and not field.check(value):
        raise ConfigError(field.name, value, field.allowed)
    return value


def parse_override(text: str) -> tuple[str, Any]:
    """``'section.key=value'`` -> (name, value). The value is read as TOML when it can be
    (numbers, booleans, quoted strings), else taken as a bare string."""
    if "=" not in text:
        raise ConfigError("--set", text, "must look like section.key=value")
    name, raw = (part.strip() for part in text.split("=", 1))
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return name, value


def load_toml(path: str | Path) -> dict:
    path = Path(path)
    try:
        with path.open("rb") as fh:
            return tomllib.load(fh)
    except FileNotFoundError:
        raise ConfigError("--config", str(path), "no such file") from None
    except IsADirectoryError:
        raise ConfigError("--config", str(path), "is a directory, not a TOML file") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError("--config", str(path), f"is not valid TOML ({exc})") from None
    except UnicodeDecodeError:
        raise ConfigError("--config", str(path), "is not a UTF-8 text file") from None


def _flatten(user: Mapping) -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for section, body in user.items():
        if section not in SECTIONS:
            close = difflib.get_close_matches(str(section), SECTIONS, n=1)
            hint = f"; did you mean [{close[0]}]?" if close else ""
            raise ConfigError(f"[{section}]", "section", f"unknown section; allowed: "
                              f"{', '.join(SECTIONS)}{hint}")
        if not isinstance(body, Mapping):
            raise ConfigError(str(section), body, "must be a table of key = value")
        for key, value in body.items():
            flat[f"{section}.{key}"] = value
    return flat


def resolve_config(source: str | Path | Mapping | None = None,
                   overrides: list[str] | Mapping[str, Any] | None = None) -> dict:
    """The complete, validated config from a TOML path or dict plus overrides.

    Derived defaults (material properties, solid-head mass) are filled in, so the result
    says exactly what a run used.
    """
    user = load_toml(source) if isinstance(source, (str, Path)) else dict(source or {})
    flat = _flatten(user)
    if isinstance(overrides, Mapping):
        flat.update(overrides)
    else:
        flat.update(parse_override(o) for o in overrides or [])

    resolved = {section: {} for section in SECTIONS}
    for name, value in flat.items():
        if name not in FIELDS:
            raise ConfigError(name, value, f"unknown config key{_suggest(name)}")
        field = FIELDS[name]
        resolved[field.section][field.key] = _coerce(field, value)
    for field in SCHEMA:
        resolved[field.section].setdefault(field.key, field.default)

    imp = resolved["implant"]
    material = MATERIALS[imp["material"]]
    for key in ("youngs_modulus_Pa", "poisson_ratio", "density_kg_m3"):
        if imp[key] is None:
            imp[key] = getattr(material, key)
    if imp["radial_clearance_m"] >= imp["head_radius_m"]:
        raise ConfigError("implant.radial_clearance_m", imp["radial_clearance_m"],
                          f"must be smaller than implant.head_radius_m = {imp['head_radius_m']}")
    if imp["head_mass_kg"] is None:
        imp["head_mass_kg"] = imp["density_kg_m3"] * 4.0 / 3.0 * math.pi * imp["head_radius_m"] ** 3
    return resolved


def _toml_value(value) -> str:
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, float):
        return repr(value) if (1e-3 <= abs(value) < 1e7 or value == 0.0) else f"{value:.6g}"
    return str(value)


def default_config_toml() -> str:
    """The complete default config as commented TOML, ready to copy and edit."""
    lines = ["# squeaklab simulation config. All values in SI units; keys carry their unit.",
             "# Commented keys default to a derived value (e.g. the material's modulus).",
             "# Use: squeaklab simulate --config this.toml [--set section.key=value ...]"]
    for section in SECTIONS:
        lines += ["", f"[{section}]"]
        for field in (f for f in SCHEMA if f.section == section):
            note = field.doc
            if field.choices:
                note += f"; one of: {', '.join(field.choices)}"
            lines.append(f"# {note}")
            if field.default is None:
                example = {"youngs_modulus_Pa": 358e9, "poisson_ratio": 0.23,
                           "density_kg_m3": 4370.0, "head_mass_kg": 0.075}[field.key]
                lines.append(f"# {field.key} = {_toml_value(example)}")
            else:
                lines.append(f"{field.key} = {_toml_value(field.default)}")
    return "\n".join(lines) + "\n"
