"""From a resolved config to the numbers the physics uses: the derived constants
(``Derived``) and the compiled core's parameter vector (``core.layout``). ``simulate`` and
the stability map compute both once per run and pass them on."""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import asdict, dataclass

import numpy as np

from ..base.search import FAILS_AT_HIGH, FOUND, HOLDS_AT_LOW
from ..core import layout as L
from .materials import compliance
from .rim import fill_rig, fill_rim


def contact_stiffness(head_radius_m: float, cup_radius_m: float, sigma_head: float,
                      sigma_cup: float) -> float:
    """K of eq. 19 for a ball in a conforming socket, N/m^1.5."""
    return 4.0 / (3.0 * (sigma_head + sigma_cup)) * math.sqrt(
        head_radius_m * cup_radius_m / (cup_radius_m - head_radius_m))


@dataclass(frozen=True)
class Derived:
    """Mass, inertia, stiffness and Hertz constants that follow from a resolved config
    (a result file stores them as its ``metadata["derived"]``)."""
    head_mass_kg: float
    head_inertia_kg_m2: float
    cup_radius_m: float
    contact_stiffness_N_m1_5: float
    effective_radius_m: float         # R* = R_b R_c / (R_c - R_b)
    effective_modulus_Pa: float       # E* with 1/E* = sigma_b + sigma_c

    def as_dict(self) -> dict:
        return asdict(self)


def derive(cfg) -> Derived:
    """The derived constants of a resolved ``Config``.

    >>> from squeaklab.inputs.config import resolve_config
    >>> d = derive(resolve_config({"implant": {"head_radius_m": 0.014}}))
    >>> round(d.head_mass_kg, 4), f"{d.contact_stiffness_N_m1_5:.3g}"
    (0.0502, '5e+11')
    """
    imp = cfg.implant
    rb, c = imp.head_radius_m, imp.radial_clearance_m
    rc = rb + c
    sigma = compliance(imp.youngs_modulus_Pa, imp.poisson_ratio)
    mass = imp.head_mass_kg
    return Derived(head_mass_kg=mass, head_inertia_kg_m2=0.4 * mass * rb * rb, cup_radius_m=rc,
                   contact_stiffness_N_m1_5=contact_stiffness(rb, rc, sigma, sigma),
                   effective_radius_m=rb * rc / (rc - rb), effective_modulus_Pa=1.0 / (2.0 * sigma))


@dataclass(frozen=True)
class StemMatrices:
    """The compliant stem's spring-damper in the cup frame, from its principal directions
    (axis, bending_axis, axis x bending_axis) and natural frequencies with the head held fixed."""
    directions: np.ndarray            # rows: a_1 (axial), a_2, a_3 (bending), unit vectors
    frequencies_Hz: np.ndarray        # f_1, f_2, f_3
    stiffness_N_m: np.ndarray         # K_s = m_s sum_i (2 pi f_i)^2 a_i a_i^T
    damping_N_s_m: np.ndarray         # C_s = 2 zeta m_s sum_i (2 pi f_i) a_i a_i^T
    compliance_m_N: np.ndarray        # K_s^-1


def _unit(vector) -> np.ndarray:
    """The vector normalized without overflow or underflow: scaled by its largest component
    first (a direction of [1e200, 1e200, 0] or [1e-320, 0, 0] is as good as any)."""
    vector = np.asarray(vector, dtype=float)
    scaled = vector / np.max(np.abs(vector))
    return scaled / np.linalg.norm(scaled)


def stem_directions(axis, bending_axis) -> np.ndarray | None:
    """The stem's principal directions as rows: a_1 = axis normalized, a_2 = bending_axis
    without its part along a_1, normalized, a_3 = a_1 x a_2; None when bending_axis is
    (numerically) parallel to axis."""
    axial = _unit(axis)
    given = _unit(bending_axis)
    bending = given - (given @ axial) * axial
    if np.linalg.norm(bending) <= 1e-6 * np.linalg.norm(given):
        return None
    bending = bending / np.linalg.norm(bending)
    return np.vstack([axial, bending, np.cross(axial, bending)])


def stem_matrices(cfg) -> StemMatrices:
    """K_s, C_s and K_s^-1 of the ``[stem]`` section (whatever its model)."""
    stem = cfg.stem
    directions = stem_directions(stem.axis, stem.bending_axis)
    frequencies = np.array([stem.axial_frequency_Hz, stem.bending_frequency_1_Hz, stem.bending_frequency_2_Hz])
    omega = 2.0 * math.pi * frequencies
    outer = np.einsum("ij,ik->ijk", directions, directions)
    m = stem.mass_kg
    return StemMatrices(directions, frequencies, np.einsum("i,ijk->jk", m * omega ** 2, outer),
                        np.einsum("i,ijk->jk", 2.0 * stem.damping_ratio * m * omega, outer),
                        np.einsum("i,ijk->jk", 1.0 / (m * omega ** 2), outer))


def model_vector(cfg, derived: Derived | None = None) -> np.ndarray:
    """Pack a resolved ``Config`` (and its ``Derived``, computed when not given) into the
    core's parameter array (core.layout)."""
    d = derived if derived is not None else derive(cfg)
    model = np.zeros(L.N_MODEL)
    model[L.MASS_KG] = d.head_mass_kg
    model[L.HEAD_RADIUS_M] = cfg.implant.head_radius_m
    model[L.CLEARANCE_M] = cfg.implant.radial_clearance_m
    model[L.STIFFNESS_N_M15] = d.contact_stiffness_N_m1_5
    model[L.CONTACT_LAW] = L.CONTACT_CODES[cfg.contact.model]
    model[L.RESTITUTION] = cfg.contact.restitution
    model[L.IMPACT_VELOCITY_FLOOR_M_S] = cfg.contact.impact_velocity_floor_m_s
    model[L.FRICTION_LAW] = L.FRICTION_CODES[cfg.friction.law]
    model[L.MU_STATIC] = cfg.friction.static
    model[L.MU_DYNAMIC] = cfg.friction.dynamic
    model[L.V0_M_S] = cfg.friction.v0_m_s
    model[L.XI_S_M] = cfg.friction.xi_s_m
    model[L.GRAVITY_M_S2] = cfg.gait.gravity_m_s2
    model[L.INERTIA_KG_M2] = d.head_inertia_kg_m2
    model[L.EFFECTIVE_RADIUS_M] = d.effective_radius_m
    model[L.EFFECTIVE_MODULUS_PA] = d.effective_modulus_Pa
    model[L.SUPPORT_DAMPING_N_S_M] = cfg.support.damping_N_s_m
    model[L.CONTACT_DAMPING_S_M] = cfg.contact.damping_s_m
    fill_rim(model, cfg, d)
    fill_rig(model, cfg)
    return model


def contact_label(contact: Mapping) -> str:
    """The contact law with its damping constant (``contact``: a config's [contact] as a dict)."""
    model = contact["model"]
    if model == "hunt-crossley":
        return f"Hunt–Crossley, α {contact['damping_s_m']:g} s/m (the same damping in every contact)"
    if model == "hertz":
        return "Hertz (no damping)"
    return f"{model}, c_e {contact['restitution']:g} at each contact's own δ̇⁻"


def friction_label(friction: Mapping) -> str:
    """The friction law with the coefficients it uses (``friction``: a config's [friction] as a
    dict): Coulomb has one, the lubricated law its lubricant and its two ends."""
    law = friction["law"]
    if law == "coulomb":
        return f"Coulomb μ {friction['dynamic']:g}"
    if law == "lubricated":
        return (f"lubricated ({friction['lubricant']}, η {1e3 * friction['viscosity_Pa_s']:.3g} mPa s), "
                f"μ_b {friction['boundary']:g}, μ_f {friction['full_film']:g}")
    if law == "none":
        return "none"
    return f"{law} c_f {friction['static']:g}, c_d {friction['dynamic']:g}"


def stem_vector(cfg) -> np.ndarray | None:
    """The core's stem array (core.layout STEM_*) for a compliant stem, None for a rigid one."""
    if cfg.stem.model != "compliant":
        return None
    matrices = stem_matrices(cfg)
    stem = np.zeros(L.N_STEM)
    stem[L.STEM_MASS_KG] = cfg.stem.mass_kg
    stem[L.STEM_STIFFNESS_N_M:L.STEM_STIFFNESS_N_M + 9] = matrices.stiffness_N_m.ravel()
    stem[L.STEM_DAMPING_N_S_M:L.STEM_DAMPING_N_S_M + 9] = matrices.damping_N_s_m.ravel()
    stem[L.STEM_COMPLIANCE_M_N:L.STEM_COMPLIANCE_M_N + 9] = matrices.compliance_m_N.ravel()
    return stem


# the coefficient a critical-friction search moves, by friction law
FRICTION_SEARCH_KEYS = {"stribeck": "friction.static", "coulomb": "friction.dynamic",
                        "lubricated": "friction.boundary"}
# a critical-friction search's outcome (base.search), in the same words for the linear map and the time domain
ONSET_STATUS = {FOUND: "found", HOLDS_AT_LOW: "squeaks at the lowest friction searched",
                FAILS_AT_HIGH: "does not squeak up to the highest friction searched"}


def friction_search_key(cfg) -> str:
    """``friction.static`` for the Stribeck law (``friction.dynamic`` follows at its base
    ratio), ``friction.dynamic`` for Coulomb (its one coefficient), ``friction.boundary`` for the
    lubricated law (with ``friction.full_film`` at the same value: the film's level is then that
    coefficient over the whole gait, whatever the film, so the onset is a friction level, as Fan
    et al. 2013 measure it)."""
    from ..base.errors import SqueaklabError

    law = cfg.friction.law
    if law not in FRICTION_SEARCH_KEYS:
        raise SqueaklabError(f"friction.law = {law!r}: a critical friction needs friction to search "
                             f"(stribeck, coulomb or lubricated)")
    return FRICTION_SEARCH_KEYS[law]


def friction_values(cfg, friction: float, ratio: float) -> dict[str, float]:
    """The ``section.key`` values that put the searched coefficient of ``cfg``'s law at
    ``friction`` (for Stribeck, ``friction.dynamic`` at ``ratio`` of it; for the lubricated law
    ``friction.full_film`` too)."""
    key = friction_search_key(cfg)
    if key == "friction.dynamic":
        return {"friction.dynamic": friction}
    if key == "friction.boundary":
        return {"friction.boundary": friction, "friction.full_film": friction}
    return {"friction.static": friction, "friction.dynamic": ratio * friction}


def dynamic_to_static_ratio(cfg) -> float:
    """friction.dynamic / friction.static of a config (0 without static friction): the ratio a
    critical-friction search keeps while it moves friction.static."""
    friction = cfg.friction
    return friction.dynamic / friction.static if friction.static > 0 else 0.0
