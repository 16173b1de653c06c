"""The simulation config: one schema drives validation, defaults and ``squeaklab config``.

A config is given as a nested dict ``{section: {key: value}}`` (or TOML) with
unit-suffixed keys in SI units. ``resolve_config`` takes a TOML path, a (partial) dict or
nothing, plus ``section.key=value`` overrides, and returns the complete, validated, frozen
``Config``; every error is a ``ConfigError`` whose message names the field, the value and
what is allowed. ``argument`` checks a Python keyword argument by the same rules.

Every number has a physical range, not only a sign, so that a typo (a head radius in mm,
a 400-digit integer) is refused before anything is computed. The ranges are generous
(they admit every hip bearing and test rig we know of) and are printed by
``squeaklab config``.

The schema is the section classes below: each attribute is declared once, with its type for
editors and type checkers and its ``Field`` (default, range, unit, doc) for the rest. A key that
only one kind of model uses (a ``[stem]`` key of the beam, say) names the values of its
section's selector (``stem.model``) that use it: a design's identity leaves it out elsewhere,
``squeaklab config`` lists it under them, and setting it where it does nothing warns.
"""
from __future__ import annotations

import difflib
import functools
import hashlib
import math
import numbers
import tomllib
import warnings
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, ClassVar
from collections.abc import Mapping

from ..core.layout import CONTACT_CODES, FRICTION_CODES, IMPACT_CONTACT_MODELS, METHOD_CODES, STEP_CONTROL_CODES
from ..base.errors import ConfigError, ConfigWarning, ParameterError, SqueaklabError, name, shown
from .film import LUBRICANTS
from .materials import MATERIALS, STEM_MATERIALS

FLOAT, INT, STR, VECTOR = "number", "whole number", "string", "3-vector"
MAX_CONFIG_BYTES = 1 * 2**20


@dataclass(frozen=True)
class Field:
    section: str
    key: str
    kind: str
    default: Any                     # None: derived (from the material, or not used)
    doc: str
    low: float | None = None         # allowed range of a number
    high: float | None = None
    open_low: bool = False           # the bound itself is excluded
    open_high: bool = False
    unit: str = ""
    choices: tuple[str, ...] = ()
    # the key does something only where the key ``selector`` ("stem.model") has one of the
    # values ``used_by``; empty: always
    selector: str = ""
    used_by: tuple[str, ...] = ()

    @property
    def name(self) -> str:
        return f"{self.section}.{self.key}" if self.section else self.key

    @property
    def allowed(self) -> str:
        if self.kind == VECTOR:
            return "must be three finite numbers [x, y, z], not all zero"
        if self.choices:
            return f"must be one of {', '.join(map(str, self.choices))}"
        if self.low is None:
            return f"must be a {self.kind}"
        lo = "(" if self.open_low else "["
        hi = ")" if self.open_high else "]"
        unit = f" {self.unit}" if self.unit else ""
        kind = "a whole number" if self.kind == INT else "a number"
        return f"must be {kind} in {lo}{self.low:g}, {self.high:g}{hi}{unit}"

    def in_range(self, value: float) -> bool:
        above = value > self.low if self.open_low else value >= self.low
        below = value < self.high if self.open_high else value <= self.high
        return above and below

    def used_with(self, selected: str) -> bool:
        """Whether the key does anything when its selector has the value ``selected``."""
        return not self.selector or selected in self.used_by


def _declare(kind, default, doc, low=None, high=None, unit="", *, open_low=False, open_high=False, choices=(),
             used_by=(), selector=""):
    """One attribute of a section class: a dataclass field carrying what its ``Field`` needs
    (``selector``: the key whose values ``used_by`` names, when not the section's own)."""
    return field(metadata={"schema": {"kind": kind, "default": default, "doc": doc, "low": low, "high": high,
                                      "unit": unit, "open_low": open_low, "open_high": open_high,
                                      "choices": tuple(choices)},
                           "used_by": tuple(used_by), "selector": selector})


def number(default, doc, low, high, unit="", *, open_low=False, open_high=False, used_by=(), selector=""):
    return _declare(FLOAT, default, doc, low, high, unit, open_low=open_low, open_high=open_high, used_by=used_by,
                    selector=selector)


def whole(default, doc, low, high, *, used_by=()):
    return _declare(INT, default, doc, low, high, used_by=used_by)


def text(default, doc, choices=(), *, used_by=()):
    return _declare(STR, default, doc, choices=choices, used_by=used_by)


def vector(default, doc, *, used_by=()):
    return _declare(VECTOR, tuple(default), doc, used_by=used_by)


# the keys that override the properties of a section's ``material`` (each defaults to the material's)
MATERIAL_KEYS = ("youngs_modulus_Pa", "poisson_ratio", "density_kg_m3")


def _material_overrides(cls, what: str, modulus_high_Pa: float, used_by=()):
    """Declare ``MATERIAL_KEYS`` on ``cls``, after its ``material`` key (one declaration for every
    section that names a material)."""
    declared = {"youngs_modulus_Pa": (float, number(None, f"{what} Young's modulus E (default: the material's)",
                                                    1e9, modulus_high_Pa, "Pa", used_by=used_by)),
                "poisson_ratio": (float, number(None, f"{what} Poisson's ratio nu (default: the material's)", 0.0,
                                                0.5, open_high=True, used_by=used_by)),
                "density_kg_m3": (float, number(None, f"{what} density rho (default: the material's)", 500.0,
                                                25_000.0, "kg/m3", used_by=used_by))}
    annotations = {}
    for key, kind in cls.__annotations__.items():
        annotations[key] = kind
        if key == "material":
            for name_, (kind_, declaration) in declared.items():
                annotations[name_] = kind_.__name__
                setattr(cls, name_, declaration)
    cls.__annotations__ = annotations
    return cls


class ConfigSection:
    """What every section class shares (``Config.implant`` and the others)."""
    SECTION: ClassVar[str] = ""
    FIELDS: ClassVar[tuple[Field, ...]] = ()

    def as_dict(self) -> dict:
        return {f.key: list(v) if isinstance(v := getattr(self, f.key), tuple) else v for f in self.FIELDS}


def _section(section: str, selector: str = "", materials: tuple | None = None):
    """Make the decorated class the frozen dataclass of config section ``section``; its
    attributes' declarations become its ``FIELDS`` (a key that lists ``used_by`` values is used
    only where the section's ``selector`` key has one of them). ``materials``: (what, highest
    modulus, used_by) declares ``MATERIAL_KEYS`` after its ``material`` key."""
    def make(cls):
        if materials is not None:
            _material_overrides(cls, *materials)
        cls = dataclass(frozen=True)(cls)
        cls.SECTION = section
        cls.FIELDS = tuple(Field(section, f.name, **f.metadata["schema"],
                                 selector=(f.metadata["selector"] or f"{section}.{selector}") if f.metadata["used_by"]
                                 else "", used_by=f.metadata["used_by"]) for f in fields(cls))
        cls.__doc__ = f"The [{section}] section of a resolved config (``squeaklab config`` lists its keys)."
        return cls
    return make


CONTACT_MODELS = tuple(CONTACT_CODES)
FRICTION_LAWS = tuple(FRICTION_CODES)
GAIT_PRESETS = ("iso14242-1", "iso14242-4", "walking")
ISO_EDGE = ("iso14242-4",)
STEM_MODELS = ("rigid", "compliant", "matrices", "beam")
STEM_SUPPORTS = ("bone", "clamped")
SOLVER_METHODS = tuple(METHOD_CODES)          # the core's table (core.layout), in the config's words
COMPLIANT, MATRICES, BEAM = ("compliant",), ("matrices",), ("beam",)
STRIBECK, COULOMB, LUBRICATED = ("stribeck",), ("coulomb",), ("lubricated",)
HUNT_CROSSLEY, IMPACT_LAWS = ("hunt-crossley",), IMPACT_CONTACT_MODELS


@_section("implant", materials=("the ceramic's", 1.2e12))
class ImplantConfig(ConfigSection):
    head_radius_m: float = number(0.016, "femoral head radius R_b (32 mm head); 5-40 mm covers 10-80 mm heads",
                                  0.005, 0.040, "m")
    radial_clearance_m: float = number(50e-6, "radial clearance c = R_c - R_b (CoC: 20-75 um)", 1e-6, 500e-6, "m")
    material: str = text("biolox-delta", "ceramic of head and liner", MATERIALS)
    head_mass_kg: float = number(None, "mass of the moving head (default: a solid ceramic sphere of radius R_b)",
                                 1e-3, 5.0, "kg")
    cup_inclination_deg: float = number(45.0, "radiographic cup inclination", 0.0, 90.0, "deg")
    cup_anteversion_deg: float = number(0.0, "radiographic cup anteversion", -45.0, 45.0, "deg")
    cup_coverage_deg: float = number(180.0, "the bearing surface's coverage angle, a spherical cap about the "
                                     "cup's pole (180 = a full hemisphere; real liners are often 160-170, which no "
                                     "source in docs/model.md gives for a named product, so 180 stays)", 90.0, 180.0,
                                     "deg", open_low=True)
    rim_radius_m: float = number(1e-3, "radius r_e of the convex edge (chamfer or fillet) between the bearing "
                                 "surface and the rim face, where an edge-loaded head touches (1 mm, the edge of "
                                 "the half-space check in docs/model.md; no product's value is cited)", 0.05e-3,
                                 5e-3, "m")
    head_roughness_m: float = number(12.5e-9, "RMS roughness Rq of the head's bearing surface: new ceramic heads "
                                     "Ra 0.01 um (Affatato & Ruggiero 2020), Rq = 1.25 Ra for a Gaussian surface; "
                                     "explanted, stripe-worn heads Ra 0.22 um", 0.1e-9, 10e-6, "m", used_by=LUBRICATED,
                                     selector="friction.law")
    liner_roughness_m: float = number(12.5e-9, "RMS roughness Rq of the liner's bearing surface (as the head's)",
                                      0.1e-9, 10e-6, "m", used_by=LUBRICATED, selector="friction.law")


@_section("contact", selector="model")
class ContactConfig(ConfigSection):
    model: str = text("hunt-crossley", "normal contact force law: hunt-crossley (a constant damping of the "
                      "materials, the default), lankarani-nikravesh (the seed's, eq. 18: damping set by each "
                      "contact's delta-dot(-)), flores or hertz (no damping)", CONTACT_MODELS)
    damping_s_m: float = number(
        0.15, "Hunt-Crossley's alpha in F_n = K delta^1.5 (1 + 1.5 alpha delta-dot), a constant of the materials: "
        "the seed's restitution 0.9 at its first impact, 0.63 m/s, gives (1 - 0.9^2) / (2 x 0.63) = 0.151 s/m, inside "
        "the 0.08-0.32 s/m Marhefka & Orin 1999 measured (docs/model.md)", 0.0, 10.0, "s/m", used_by=HUNT_CROSSLEY)
    restitution: float = number(0.9, "coefficient of restitution c_e at each contact's own delta-dot(-) (Askari et "
                                "al. 2014: 0.9)", 0.0, 1.0, open_low=True, used_by=IMPACT_LAWS)
    impact_velocity_floor_m_s: float = number(
        0.01, "smallest delta-dot(-) a contact may start with; keeps grazing contacts from becoming heavily "
        "over-damped and stiff", 1e-6, 1.0, "m/s")
    reference_impact_velocity_m_s: float = number(
        0.5, "delta-dot(-) used when the run starts already in contact (solver.initial_state = 'equilibrium') "
        "and by the stability map; 0.5 m/s is the impact speed of a default start at the center", 1e-3, 10.0, "m/s",
        used_by=IMPACT_LAWS)


@_section("friction", selector="law")
class FrictionConfig(ConfigSection):
    law: str = text("stribeck", "friction law: stribeck (eq. 22, the seed's), coulomb, none, or lubricated (Coulomb "
                    "at the level the lubricant's film sets over the gait: docs/model.md)", FRICTION_LAWS)
    static: float = number(0.15, "peak (static) friction coefficient c_f; the stribeck law needs static >= dynamic",
                           0.0, 2.0, used_by=STRIBECK)
    dynamic: float = number(0.10, "sliding friction coefficient c_d; also the coefficient of the coulomb law",
                            0.0, 2.0, used_by=STRIBECK + COULOMB)
    v0_m_s: float = number(1e-4, "sliding speed over which friction rises from 0 to its peak, continuous through "
                           "zero sliding (our choice; not given by Askari et al. 2014)", 1e-7, 0.1, "m/s",
                           used_by=STRIBECK + COULOMB + LUBRICATED)
    xi_s_m: float = number(50.0, "Stribeck decay rate xi (our choice; not given by Askari et al. 2014)", 0.0, 1e5,
                           "s/m", used_by=STRIBECK)
    lubricant: str = text("serum-25", "the lubricant: dry (no film), water, serum-25 (25 % bovine serum, the ISO "
                          "14242-1 test fluid), serum or synovial; each sets a viscosity at 37 °C (docs/model.md)",
                          tuple(LUBRICANTS), used_by=LUBRICATED)
    viscosity_Pa_s: float = number(None, "the lubricant's viscosity (default: the lubricant's: water 0.69, 25 % serum "
                                   "1.3, serum 1.5, synovial 2.0 mPa s; dry 0)", 0.0, 10.0, "Pa s", used_by=LUBRICATED)
    boundary: float = number(None, "boundary friction coefficient mu_b where the film fails (default: the "
                             "lubricant's: dry and water 0.5, the ceramic pair's own, dry CoC reaching 0.3-1.0 "
                             "(JBJS Am 2008 90 Suppl 4:102); 25 % serum, serum and synovial fluid 0.1, their protein "
                             "layer's, from Bishop et al. 2013's dry moments over five times those in serum: "
                             "docs/model.md)",
                             0.0, 2.0, used_by=LUBRICATED)
    full_film: float = number(0.06, "full-film friction coefficient mu_f: fluid-film CoC about 0.06 (Walter et al. "
                              "2008, as Fan et al. 2013 cite it)", 0.0, 2.0, used_by=LUBRICATED)


@_section("support")
class SupportConfig(ConfigSection):
    damping_N_s_m: float = number(
        0.0, "viscous damping of the head center's motion relative to the cup, standing for the dissipation of "
        "stem, bone and soft tissue (our extension; 0 = the model of Askari et al. 2014)", 0.0, 1e6, "N s/m")


@_section("stem", selector="model", materials=("the alloy's", 1e12, BEAM))
class StemConfig(ConfigSection):
    model: str = text("rigid", "rigid: the head carries the gait load itself (the model of Askari et al. 2014); "
                      "compliant: the load acts on a stem body joined to the head by a spring-damper; matrices: the "
                      "head is a node of a linear structure read from stem.file; beam: the head on a neck and shaft "
                      "of beam elements built from the stem's drawing", STEM_MODELS)
    mass_kg: float = number(0.4, "effective mass m_s of the stem-femur body that carries the load to the head (from "
                            "a modal analysis or the driving-point response at the head)", 0.01, 20.0, "kg",
                            used_by=COMPLIANT)
    axial_frequency_Hz: float = number(8000.0, "axial natural frequency f_1 of the stem body on its spring with the "
                                       "head held fixed: k_1 = m_s (2 pi f_1)^2", 100.0, 1e7, "Hz", used_by=COMPLIANT)
    bending_frequency_1_Hz: float = number(2000.0, "natural frequency along bending_axis, head held fixed", 100.0,
                                           1e7, "Hz", used_by=COMPLIANT)
    bending_frequency_2_Hz: float = number(2200.0, "natural frequency along axis x bending_axis, head held fixed",
                                           100.0, 1e7, "Hz", used_by=COMPLIANT)
    axis: tuple = vector((0.0, 0.0, 1.0), "the stem's axial direction a_1 in the cup frame, distal to proximal "
                         "(normalized)", used_by=COMPLIANT + BEAM)
    bending_axis: tuple = vector((1.0, 0.0, 0.0), "compliant: first bending direction a_2 (its part along axis is "
                                 "removed; the second is axis x bending_axis); beam: the direction the neck leans "
                                 "toward, in the plane of the neck", used_by=COMPLIANT + BEAM)
    damping_ratio: float = number(0.02, "modal damping ratio zeta: compliant, of the three stem directions (c_i = "
                                  "2 zeta m_s (2 pi f_i)); matrices without C and beam, of every elastic mode of the "
                                  "structure", 0.0, 2.0, used_by=COMPLIANT + MATRICES + BEAM)
    file: str = text("", "the structure file (.npz with M, K, head_dofs, load_dofs; optional C, load_matrix, "
                     "node_names, node_dofs; docs/model.md)", used_by=MATRICES)
    output_node: str = text("load", "the node whose motion a result records as the stem's (--body stem): load, "
                            "head, or a named node (beam: shoulder, distal, femur)", used_by=MATRICES + BEAM)
    mode_cutoff_Hz: float = number(12500.0, "the structure's modes with the head held are kept up to this frequency "
                                   "(Craig-Bampton; the static load path is kept whole); 12.5 kHz keeps the five "
                                   "literature stems' onset, its pitch and the cycle's f0 within 0.5 % of a 60 kHz "
                                   "reference (benchmarks/cutoff_convergence.py)", 500.0, 1e7, "Hz",
                                   used_by=MATRICES + BEAM)
    material: str = text("titanium", "the stem's alloy", tuple(STEM_MATERIALS), used_by=BEAM)
    neck_length_m: float = number(0.035, "shoulder to head center", 0.005, 0.2, "m", used_by=BEAM)
    neck_diameter_m: float = number(0.012, "the neck's diameter (a 12/14 taper)", 0.002, 0.05, "m", used_by=BEAM)
    shaft_length_m: float = number(0.13, "the shaft's length, shoulder to distal tip", 0.02, 0.5, "m", used_by=BEAM)
    shaft_diameter_m: float = number(0.013, "the shaft's mean diameter", 0.003, 0.06, "m", used_by=BEAM)
    ccd_angle_deg: float = number(135.0, "the neck-shaft (CCD) angle; 180 for a straight stem", 90.0, 180.0, "deg",
                                  used_by=BEAM)
    support: str = text("bone", "bone (the shaft on a Winkler foundation along its length, as a cementless stem in "
                        "the femur) or clamped (at its distal end, a potted stem on a simulator)", STEM_SUPPORTS,
                        used_by=BEAM)
    bone_stiffness_N_m2: float = number(1.3e10, "support = bone: the foundation's stiffness per meter of shaft "
                                        "(Vesic's beam-on-solid estimate for cortical bone, docs/model.md)", 1e6, 1e13,
                                        "N/m2", used_by=BEAM)
    femur_mass_kg: float = number(0.5, "the femur body the shaft sits in, which carries the gait load", 0.01, 50.0,
                                  "kg", used_by=BEAM)
    tissue_stiffness_N_m: float = number(0.0, "soft tissue's spring from the femur body to ground (anchored where "
                                         "the femur rests under the load: it carries no static load); 0 = none", 0.0,
                                         1e10, "N/m", used_by=BEAM)
    tissue_damping_N_s_m: float = number(0.0, "soft tissue's damper from the femur body to ground; 0 = none", 0.0,
                                         1e6, "N s/m", used_by=BEAM)
    elements: int = whole(10, "beam elements over neck and shaft (shared in proportion to length)", 2, 200,
                          used_by=BEAM)


@_section("gait")
class GaitConfig(ConfigSection):
    preset: str = text("iso14242-1", "embedded gait cycle", GAIT_PRESETS)
    file: str = text("", "gait CSV (time_s, load_x_N, load_y_N, load_z_N, flexion_deg, abduction_deg, "
                     "rotation_deg); when set it replaces the preset")
    cycles: int = whole(1, "gait cycles run back to back", 1, 1000)
    period_s: float = number(1.0, "duration of one gait cycle (10 ms allows quick checks)", 0.01, 60.0, "s")
    body_weight_N: float = number(750.0, "body weight that scales the walking preset", 100.0, 3000.0, "N")
    load_frame: str = text("auto", "frame the load is given in: cup (fixed, as on a hip simulator), femur (turns "
                           "with the femur, as telemetric data), auto (the preset's own; a file must say)",
                           ("auto", "cup", "femur"))
    rotation_model: str = text("cardan", "head angular velocity: cardan (vee(R' R^T) of the x-y'-z'' Cardan "
                               "sequence) or rates (Askari et al. 2014: the angle rates as components)",
                               ("cardan", "rates"))
    gravity_m_s2: float = number(9.81, "gravity along -z of the pelvis frame", 0.0, 100.0, "m/s2")
    swing_load_N: float = number(70.0, "iso14242-4: the load through the swing phase, in place of iso14242-1's "
                                 "300 N (the Leeds microseparation studies ran 50-450 N)", 20.0, 3000.0, "N",
                                 used_by=ISO_EDGE, selector="gait.preset")
    mismatch_m: float = number(0.5e-3, "iso14242-4: the medial-lateral offset d of the cup's centre from the head's "
                               "that the rig's spring drives the head toward (Leeds: 0-4 mm)", 0.0, 5e-3, "m",
                               used_by=ISO_EDGE, selector="gait.preset")
    spring_stiffness_N_m: float = number(1e5, "iso14242-4: stiffness k of the rig's medial-lateral spring (our "
                                         "choice, 100 N/mm; docs/model.md)", 0.0, 1e8, "N/m", used_by=ISO_EDGE,
                                         selector="gait.preset")
    spring_preload_N: float = number(80.0, "iso14242-4: the spring's force F_pre when the head has moved by the "
                                     "mismatch; it pushes the head laterally with F_pre + k (d - s), s the head's "
                                     "lateral displacement (our choice: with the defaults the head rests 0.49 mm "
                                     "out on the rim at the 70 N swing load; docs/model.md)", 0.0, 5000.0, "N",
                                     used_by=ISO_EDGE, selector="gait.preset")


@_section("solver")
class SolverConfig(ConfigSection):
    method: str = text("auto", "auto: rkf45 where nothing is stiff, rosenbrock where sticking contact makes the "
                       "explicit step stability-bound, switched as the run goes; rkf45: explicit "
                       "Runge-Kutta-Fehlberg 4(5), the reference; rosenbrock: the linearly implicit, L-stable "
                       "ROS34PW2 (order 3)", SOLVER_METHODS)
    rtol: float = number(1e-6, "relative error tolerance", 1e-12, 1e-2)
    atol_position_m: float = number(1e-10, "absolute tolerance on head position", 1e-16, 1e-6, "m")
    atol_velocity_m_s: float = number(1e-6, "absolute tolerance on head velocity", 1e-12, 0.1, "m/s")
    sample_rate_Hz: float = number(200_000.0, "output sample rate (dense output, not zero-order hold)", 40_000.0,
                                   2e6, "Hz")
    max_step_s: float = number(1e-4, "largest step the integrator may take", 1e-9, 1e-2, "s")
    max_steps: int = whole(100_000_000, "accepted-step budget for the whole run", 1, 10**10)
    step_control: str = text("pi", "how an accepted step sets the next: pi (Gustafsson's PI controller, which also "
                             "weighs the previous step's error: steady where a stiff mode bounds an explicit step; "
                             "the default) or elementary (h (0.9/err)^(1/(q+1)), the default up to 0.6.0; "
                             "docs/model.md)", tuple(STEP_CONTROL_CODES))
    initial_state: str = text("center", "center: head at rest at the cup center (the first contact is a real "
                              "impact); equilibrium: at rest at its static penetration under the initial load",
                              ("center", "equilibrium"))


@_section("resources")
class ResourcesConfig(ConfigSection):
    memory_budget_MiB: float = number(0.0, "memory a run may use; 0 = half of this machine's memory (does not "
                                      "change results)", 0.0, 1e7, "MiB")


SECTION_CLASSES: dict[str, type[ConfigSection]] = {cls.SECTION: cls for cls in (
    ImplantConfig, ContactConfig, FrictionConfig, SupportConfig, StemConfig, GaitConfig, SolverConfig,
    ResourcesConfig)}
SCHEMA: tuple[Field, ...] = tuple(f for cls in SECTION_CLASSES.values() for f in cls.FIELDS)

FIELDS: dict[str, Field] = {f.name: f for f in SCHEMA}
SECTIONS: tuple[str, ...] = tuple(dict.fromkeys(f.section for f in SCHEMA))
# sections that say how to run, not what: left out of a config's identity (sweep hashes)
RUN_ONLY_SECTIONS = ("resources",)


SUGGEST_CUTOFF = 0.75     # difflib similarity: a typo, not merely a key of similar length


def suggest_key(key: str) -> str:
    """A close match only when it is close (a typo), else the keys of the section named."""
    close = difflib.get_close_matches(key, list(FIELDS), n=1, cutoff=SUGGEST_CUTOFF)
    if close:
        return f"; did you mean {close[0]}?"
    section, _, leaf = key.partition(".")
    keys = [f.key for f in SCHEMA if f.section == section]
    if not keys:
        return ""
    close = difflib.get_close_matches(leaf, keys, n=1, cutoff=SUGGEST_CUTOFF)
    return f"; did you mean {section}.{close[0]}?" if close else f"; [{section}] has {', '.join(keys)}"


def _coerce_vector(field: Field, value) -> tuple[float, float, float]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 3:
        raise ConfigError(field.name, value, field.allowed)
    # every element a number, as every other number: a string is refused, not converted
    if any(isinstance(v, bool) or not isinstance(v, numbers.Real) for v in value):
        raise ConfigError(field.name, list(value), f"{field.allowed}; each element a number")
    try:
        vector = tuple(float(v) for v in value)
    except OverflowError:
        raise ConfigError(field.name, value, field.allowed) from None
    if len(vector) != 3 or not all(math.isfinite(v) for v in vector) or not any(vector):
        raise ConfigError(field.name, value, field.allowed)
    return vector


# a length typed in millimeters, micrometers or nanometers where meters are asked for
_UNIT_SLIPS = {"m": (("mm", 1e-3), ("µm", 1e-6), ("nm", 1e-9))}


def _unit_hint(field: Field, number: float) -> str:
    meant = [f"{number:g} {unit} is {number * factor:g} {field.unit}"
             for unit, factor in _UNIT_SLIPS.get(field.unit, ()) if field.in_range(number * factor)]
    return f" ({'; '.join(meant)})" if meant else ""


def _coerce(field: Field, value):
    if field.kind == VECTOR:
        return _coerce_vector(field, value)
    if field.kind in (FLOAT, INT):
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise ConfigError(field.name, value, f"{field.allowed}, not a {type(value).__name__}")
        if field.kind == INT and not isinstance(value, numbers.Integral):
            raise ConfigError(field.name, value, field.allowed)
        try:
            number = float(value)
        except OverflowError:
            raise ConfigError(field.name, value, field.allowed) from None
        if not math.isfinite(number) or not field.in_range(number):
            raise ConfigError(field.name, value, field.allowed + _unit_hint(field, number))
        return int(value) if field.kind == INT else number
    if not isinstance(value, str):
        raise ConfigError(field.name, value, "must be a string")
    if field.choices and value not in field.choices:
        close = ([c for c in field.choices if c.startswith(value)]
                 or difflib.get_close_matches(value, field.choices, n=1))
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ConfigError(field.name, value, f"{field.allowed}{hint}")
    return value


def parse_override(text: str) -> tuple[str, Any]:
    """``'section.key=value'`` -> (name, value). The value is read as TOML when it can be
    (numbers, booleans, quoted strings), else taken as a bare string."""
    if "=" not in text:
        raise SqueaklabError(f"{name('overrides')} {text!r}: must look like section.key=value")
    key, raw = (part.strip() for part in text.split("=", 1))
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


def parse_overrides(texts) -> dict[str, Any]:
    """Several ``section.key=value`` texts; a key given twice is refused (the second would
    silently win)."""
    out: dict[str, Any] = {}
    for text in texts or []:
        key, value = parse_override(text)
        if key in out:
            raise SqueaklabError(f"{name('overrides')}: {shown(key)} is given twice "
                                 f"({out[key]!r} and {value!r}); give it once")
        out[key] = value
    return out


def load_toml(path: str | Path) -> dict:
    from ..base.files import read_input

    where = f"{name('source')} {str(path)!r}"
    if Path(path).suffix.lower() == ".npz":
        raise SqueaklabError(f"{where}: is a result (or structure) file, not a TOML config; a run's config is "
                             "in its file (squeaklab.load_result(path).config), and squeaklab config > my.toml "
                             "writes one to edit")
    data = read_input(path, MAX_CONFIG_BYTES, "source", "a TOML config")
    try:
        return tomllib.loads(data.decode("utf-8"))
    except UnicodeDecodeError:
        raise SqueaklabError(f"{where}: is not a UTF-8 text file") from None
    except tomllib.TOMLDecodeError as exc:
        raise SqueaklabError(f"{where}: is not valid TOML ({exc})") from None


# keys that name a file: relative in a config file, they are relative to that file's folder
PATH_KEYS = ("stem.file", "gait.file")


def _paths_from(folder: Path, flat: dict[str, Any]) -> dict[str, Any]:
    """``flat`` with each relative ``PATH_KEYS`` value taken from ``folder`` (a config file's), so that
    a config and the files it names move together; an override (``--set``) stays relative to the
    working folder, where it was typed."""
    out = dict(flat)
    for key in PATH_KEYS:
        value = out.get(key)
        if isinstance(value, str) and value and not Path(value).expanduser().is_absolute():
            out[key] = str(folder / value)
    return out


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


@dataclass(frozen=True)
class Config:
    """A complete, validated config: one attribute per section (``cfg.implant.head_radius_m``). Made
    by ``resolve_config``; immutable."""
    implant: ImplantConfig
    contact: ContactConfig
    friction: FrictionConfig
    support: SupportConfig
    stem: StemConfig
    gait: GaitConfig
    solver: SolverConfig
    resources: ResourcesConfig

    def as_dict(self) -> dict:
        """``{section: {key: value}}``, plain data (what a result file stores)."""
        return {section: getattr(self, section).as_dict() for section in SECTIONS}

    def used(self, field_: Field) -> bool:
        """Whether the key does anything in this config (its selector's value uses it)."""
        if not field_.selector:
            return True
        section, key = field_.selector.split(".")
        return field_.used_with(getattr(getattr(self, section), key))

    def identity(self) -> dict:
        """The part that determines the result: what sweeps hash. No run-only sections, and no key
        the config's models do not use (a rigid stem's [stem] keys, say)."""
        identity: dict = {}
        for f in SCHEMA:
            if f.section not in RUN_ONLY_SECTIONS and self.used(f):
                identity.setdefault(f.section, {})[f.key] = getattr(self, f.section).as_dict()[f.key]
        # a file's name is not its content: an edited gait or structure file is another design
        for key in FILE_KEYS:
            section, leaf = key.split(".")
            path = getattr(getattr(self, section), leaf)
            if path and self.used(FIELDS[key]):
                identity[f"{key}_sha256"] = _file_digest(path)
        return identity

    def with_values(self, changes: Mapping[str, Any]) -> Config:
        """This config with some ``section.key`` values changed, validated again. Values that
        were derived (material properties, the solid-head mass) are kept as they are: to have
        them follow a changed key, resolve the raw config with it instead (sweeps do)."""
        return resolve_config(self.as_dict(), dict(changes))


FILE_KEYS = ("gait.file", "stem.file")         # keys that name a file whose content is part of a design


def _file_digest(path: str) -> str:
    try:
        info = Path(path).expanduser().stat()
    except OSError:
        return "unreadable"        # the run itself says why, in its own words
    return _digest_of(str(Path(path).expanduser().resolve()), info.st_mtime_ns, info.st_size)


@functools.lru_cache(maxsize=32)
def _digest_of(path: str, mtime_ns: int, size: int) -> str:
    """A file's sha256, read once per version of it: a sweep hashes every case's config, and a
    structure file may be 64 MiB."""
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError:
        return "unreadable"


def resolve_config(source: str | Path | Mapping | Config | None = None,
                   overrides: list[str] | Mapping[str, Any] | None = None) -> Config:
    """The complete, validated config from a TOML path, a dict or a Config, plus overrides.

    Parameters
    ----------
    source : path to a TOML file, dict ``{section: {key: value}}``, Config, or None
        Missing keys take their defaults (``squeaklab config`` lists them).
    overrides : list of ``"section.key=value"`` texts, or dict ``{"section.key": value}``
        Applied on top of ``source``; a key given twice is refused.

    Returns
    -------
    Config
        Derived defaults (material properties, solid-head mass) are filled in, so the result
        says exactly what a run used. Every problem is a ``ConfigError`` that names the key,
        the value and what is allowed.

    Examples
    --------
    >>> cfg = resolve_config(overrides=["friction.static=0.3"])
    >>> cfg.friction.static, cfg.implant.youngs_modulus_Pa
    (0.3, 358000000000.0)
    """
    if isinstance(source, Config) and not overrides:
        return source
    if isinstance(source, Config):
        source = source.as_dict()
    if source is not None and not isinstance(source, (str, Path, Mapping)):
        raise SqueaklabError(f"{name('source')} = {source!r}: must be a TOML path, a dict or None")
    user = load_toml(source) if isinstance(source, (str, Path)) else dict(source or {})
    flat = _flatten(user)
    if isinstance(source, (str, Path)):
        flat = _paths_from(Path(source).parent, flat)
    given = {**overrides} if isinstance(overrides, Mapping) else parse_overrides(overrides)
    typed = {**(flat if isinstance(source, (str, Path)) else {}), **given}     # what a person typed
    flat.update(given)

    resolved = {section: {} for section in SECTIONS}
    for key, value in flat.items():
        if key not in FIELDS:
            raise ConfigError(key, value, f"unknown config key{suggest_key(key)}")
        field_ = FIELDS[key]
        resolved[field_.section][field_.key] = _coerce(field_, value)
    for field_ in SCHEMA:
        resolved[field_.section].setdefault(field_.key, field_.default)
    _derive_and_cross_check(resolved)
    config = Config(**{section: SECTION_CLASSES[section](**resolved[section]) for section in SECTIONS})
    _warn_unused(config, typed)
    return config


def unused_key_note(config: Config, key: str) -> str | None:
    """Why ``key`` does nothing in ``config`` (e.g. 'used with stem.model =
    compliant; this config's is 'rigid''), or None when it is used."""
    field_ = FIELDS[key]
    if config.used(field_):
        return None
    section, leaf = field_.selector.split(".")
    return (f"used with {field_.selector} = {' or '.join(field_.used_by)}; this config's is "
            f"{getattr(getattr(config, section), leaf)!r}, so it does nothing")


def _warn_unused(config: Config, typed: Mapping[str, Any]) -> None:
    """One warning per key typed (in a TOML file or an override) that the config's models do not
    use, unless it is at its default (a dict given in Python, such as a saved run's config, holds
    every key and is taken silently)."""
    for key, value in typed.items():
        note = unused_key_note(config, key)
        field_ = FIELDS[key]
        if note is not None and getattr(getattr(config, field_.section), field_.key) != field_.default:
            warnings.warn(ConfigWarning(f"{key} = {value!r}: {note}"), stacklevel=3)


def _derive_and_cross_check(cfg: dict) -> None:
    imp = cfg["implant"]
    material = MATERIALS[imp["material"]]
    for key in MATERIAL_KEYS:
        if imp[key] is None:
            imp[key] = getattr(material, key)
    if imp["head_mass_kg"] is None:
        imp["head_mass_kg"] = imp["density_kg_m3"] * 4.0 / 3.0 * math.pi * imp["head_radius_m"] ** 3
    from .parameters import stem_directions      # numpy, only when a config is resolved

    stem = cfg["stem"]
    alloy = STEM_MATERIALS[stem["material"]]
    for key in MATERIAL_KEYS:
        if stem[key] is None:
            stem[key] = getattr(alloy, key)
    if stem_directions(stem["axis"], stem["bending_axis"]) is None:
        raise ConfigError("stem.bending_axis", list(stem["bending_axis"]),
                          f"must not be parallel to stem.axis = {list(stem['axis'])}")
    fr = cfg["friction"]
    lubricant = LUBRICANTS[fr["lubricant"]]
    if fr["viscosity_Pa_s"] is None:
        fr["viscosity_Pa_s"] = lubricant.viscosity_Pa_s
    if fr["boundary"] is None:
        fr["boundary"] = lubricant.boundary_friction
    if fr["law"] == "lubricated" and fr["full_film"] > fr["boundary"]:
        raise ConfigError("friction.full_film", fr["full_film"],
                          f"must be <= friction.boundary = {fr['boundary']:g}: a film lowers friction from the dry "
                          "pair's")
    if fr["law"] == "stribeck" and fr["static"] < fr["dynamic"]:
        raise ConfigError("friction.static", fr["static"],
                          f"must be >= friction.dynamic = {fr['dynamic']:g}: the stribeck law "
                          "falls from its static peak c_f to the sliding level c_d")


def argument(param: str, value, kind: str = FLOAT, low: float | None = None, high: float | None = None,
             unit: str = "", *, open_low: bool = False, choices: tuple = ()):
    """Check one keyword argument of the Python API by the rules of a config ``Field``
    (kind, range, choices); returns the coerced value or raises ``ParameterError`` naming
    ``param``."""
    field = Field("", param, kind, None, "", low, high, open_low, False, unit, tuple(choices))
    if choices and value not in choices:
        raise ParameterError(param, value, field.allowed)
    if choices:
        return value
    try:
        return _coerce(field, value)
    except ConfigError as exc:
        raise ParameterError(param, value, exc.allowed) from None


def _toml_value(value) -> str:
    if isinstance(value, (tuple, list)):
        return "[" + ", ".join(_toml_value(float(v)) for v in value) + "]"
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, float):
        return repr(value) if (1e-3 <= abs(value) < 1e7 or value == 0.0) else f"{value:.6g}"
    return str(value)


_DERIVED_EXAMPLES = {"friction.viscosity_Pa_s": 1.3e-3, "friction.boundary": 0.1, "implant.youngs_modulus_Pa": 358e9,
                     "implant.poisson_ratio": 0.23,
                     "implant.density_kg_m3": 4370.0, "implant.head_mass_kg": 0.075,
                     "stem.youngs_modulus_Pa": 110e9, "stem.poisson_ratio": 0.34, "stem.density_kg_m3": 4430.0}


def default_config_toml() -> str:
    """The complete default config as commented TOML, ready to copy and edit; a section's keys that
    only some of its models use are listed under them."""
    lines = ["# squeaklab simulation config. All values in SI units; keys carry their unit.",
             "# Commented keys default to a derived value (e.g. the material's modulus).",
             "# Use: squeaklab simulate --config this.toml [--set section.key=value ...]"]
    for section in SECTIONS:
        lines += ["", f"[{section}]"]
        group = None
        for field_ in (f for f in SCHEMA if f.section == section):
            if field_.used_by != group:
                group = field_.used_by
                if group:
                    lines += ["", f"# --- used with {field_.selector} = {' or '.join(group)} ---"]
            lines.append(f"# {field_.doc}; {field_.allowed}")
            if field_.default is None:
                lines.append(f"# {field_.key} = {_toml_value(_DERIVED_EXAMPLES[field_.name])}")
            else:
                lines.append(f"{field_.key} = {_toml_value(field_.default)}")
    return "\n".join(lines) + "\n"
