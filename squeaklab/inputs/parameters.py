"""From a resolved config to the numbers the physics uses: the derived constants
(``Derived``) and the compiled core's parameter vector (``core.layout``). ``simulate`` and
the stability map compute both once per run and pass them on."""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from ..core import layout as L
from .materials import compliance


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
    return model


def dynamic_to_static_ratio(cfg) -> float:
    """friction.dynamic / friction.static of a config (0 without static friction): the ratio a
    critical-friction search keeps while it moves friction.static."""
    friction = cfg.friction
    return friction.dynamic / friction.static if friction.static > 0 else 0.0
