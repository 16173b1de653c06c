"""The one schema of a result file: every array's name, shape, unit and source.

``simulate`` builds its arrays from it (``column`` is where the array sits in the compiled
core's sample row), ``Result.save`` writes them, ``load_result`` validates a file against it
before trusting a byte, and the tests check all three agree.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..core import layout as L

DTYPE = "float64"
SCHEMA_VERSION = 2


@dataclass(frozen=True)
class ArraySpec:
    name: str
    width: int               # 1: shape (N,); 3: shape (N, 3)
    unit: str
    description: str
    column: int | None       # first column in the core's output row; None: computed in Python
    body_array: bool = False  # present only where the body behind the head adds it (``Body.result_arrays``)
    film_array: bool = False  # present only with friction.law = "lubricated"
    edge_array: bool = False  # present only when the contact reached the liner's edge (metadata "edge_contact")

    @property
    def shape_text(self) -> str:
        return "N" if self.width == 1 else f"N×{self.width}"


RESULT_ARRAYS: tuple[ArraySpec, ...] = (
    ArraySpec("time_s", 1, "s", "sample times", None),
    ArraySpec("position_m", 3, "m", "head center relative to the cup center", L.OUT_POSITION),
    ArraySpec("velocity_m_s", 3, "m/s", "head center velocity", L.OUT_VELOCITY),
    ArraySpec("acceleration_m_s2", 3, "m/s²", "head center acceleration, from the right-hand "
              "side at the sampled state", L.OUT_EV + L.EV_ACCELERATION),
    ArraySpec("penetration_m", 1, "m", "δ = |p| − c (negative: free flight)",
              L.OUT_EV + L.EV_PENETRATION),
    ArraySpec("normal_force_N", 1, "N", "normal contact force F_n ≥ 0", L.OUT_EV + L.EV_NORMAL_FORCE),
    ArraySpec("friction_force_N", 3, "N", "friction force on the head", L.OUT_EV + L.EV_FRICTION),
    ArraySpec("sliding_velocity_m_s", 3, "m/s", "v_t of the head's contact point over the cup "
              "(eq. 8)", L.OUT_EV + L.EV_SLIDING_VELOCITY),
    ArraySpec("contact_normal", 3, "1", "n = p/|p| (zero at the exact center)",
              L.OUT_EV + L.EV_NORMAL),
    ArraySpec("load_N", 3, "N", "applied load, cup frame", L.OUT_EV + L.EV_LOAD),
    ArraySpec("angular_velocity_rad_s", 3, "rad/s", "head angular velocity Ω",
              L.OUT_EV + L.EV_OMEGA),
    ArraySpec("moment_Nm", 3, "N m", "moment the femur supplies: I dΩ/dt − R_b n × F_friction "
              "(eq. 25)", L.OUT_MOMENT),
    ArraySpec("contact_radius_m", 1, "m", "Hertz contact patch radius a", L.OUT_CONTACT_RADIUS),
    ArraySpec("contact_pressure_Pa", 1, "Pa", "Hertz peak pressure p₀", L.OUT_CONTACT_PRESSURE),
    ArraySpec("penetration_rate_m_s", 1, "m/s", "δ̇", L.OUT_EV + L.EV_PENETRATION_RATE),
    ArraySpec("impact_velocity_m_s", 1, "m/s", "the δ̇⁻ in force at each sample",
              L.OUT_IMPACT_VELOCITY),
    ArraySpec("gait_angles_deg", 3, "deg", "flexion, abduction, internal rotation", None),
    ArraySpec("stem_position_m", 3, "m", "compliant: the stem body, where the head center would sit "
              "with the stem spring unstretched; matrices and beam: the displacement of stem.output_node "
              "(not with a rigid stem)", L.OUT_STEM_POSITION, body_array=True),
    ArraySpec("stem_velocity_m_s", 3, "m/s", "its velocity (not with a rigid stem)",
              L.OUT_STEM_VELOCITY, body_array=True),
    ArraySpec("stem_acceleration_m_s2", 3, "m/s²", "its acceleration, from the right-hand side at the "
              "sampled state (not with a rigid stem)", L.OUT_EV + L.EV_STEM_ACCELERATION, body_array=True),
    ArraySpec("film_thickness_m", 1, "m", "lubricated law: the film's h_min from the gait's load and entraining "
              "speed (Hamrock & Dowson; from load_N and angular_velocity_rad_s)", None, film_array=True),
    ArraySpec("film_ratio", 1, "1", "lubricated law: λ = h_min / √(Rq_head² + Rq_liner²)", None, film_array=True),
    ArraySpec("friction_coefficient", 1, "1", "lubricated law: the friction level μ(λ) the integrator used "
              "(tabulated over the gait)", L.OUT_EV + L.EV_FRICTION_LEVEL, film_array=True),
    ArraySpec("edge_force_share", 1, "1", "the share of F_n the liner's edge carries (0 on the seat; docs/model.md, "
              "\"The rim\")", L.OUT_EV + L.EV_EDGE_SHARE, edge_array=True),
    ArraySpec("edge_pressure_Pa", 1, "Pa", "Hertz peak pressure of the edge's elliptical patch (0 off the edge)",
              L.OUT_EDGE_PRESSURE, edge_array=True),
)
COLUMNS_PER_SAMPLE = sum(spec.width for spec in RESULT_ARRAYS)


def arrays_for(body, friction_law: str = "", edge_contact: bool = False) -> tuple[ArraySpec, ...]:
    """The arrays a result holds with ``body`` behind the head (an ``inputs.bodies`` class or
    instance: every head array, and the ones the body adds), ``friction_law`` (the film's with
    the lubricated law) and ``edge_contact`` (the edge's, when the contact reached it: a run that
    never does keeps exactly the arrays it had before the liner had a rim)."""
    return tuple(spec for spec in RESULT_ARRAYS if (not spec.body_array or spec.name in body.result_arrays)
                 and (not spec.film_array or friction_law == "lubricated")
                 and (not spec.edge_array or edge_contact))

# metadata keys every result has, with their JSON types
METADATA_FIELDS: dict[str, tuple[type, ...]] = {
    "squeaklab_version": (str,),
    "schema_version": (int,),
    "config": (dict,),
    "sample_rate_Hz": (int, float),
    "start_time_s": (int, float),
    "duration_s": (int, float),
    "complete": (bool,),
}
MAX_METADATA_BYTES = 16 * 2**20
