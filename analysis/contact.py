"""Theory of the linear spring-dashpot contact, and the model a run used.

The decks derive the model in decks/common/contact_model.in and print one
line, ``CONTACT MODEL: name value ...``; `read_contact_model` reads it back
from a run directory, so analysis never retypes a derived number.

Overlap x(t) of one contact with effective mass m_eff, spring kn and damping
rate gamman (force = -kn x - m_eff gamman x'), starting at x = 0 with
approach speed v:
    w0 = sqrt(kn/m_eff),  beta = gamman/2,  w = sqrt(w0^2 - beta^2)
    x(t) = (v/w) exp(-beta t) sin(w t),  contact time tc = pi/w,
    restitution e = exp(-beta tc).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .trajectory import read_printed


def contact_time(kn: float, m_eff: float, e: float) -> float:
    """Duration [T] of a contact that ends with restitution e (exact)."""
    return float(np.sqrt(np.pi**2 + np.log(e) ** 2) * np.sqrt(m_eff / kn))


def damping_rate(kn: float, m_eff: float, e: float) -> float:
    """gamman [1/T] that gives restitution e for this m_eff."""
    return float(-2.0 * np.log(e) / contact_time(kn, m_eff, e))


def peak_overlap(v: float, kn: float, m_eff: float, e: float) -> float:
    """Largest overlap [L] of a contact met at approach speed v (exact)."""
    w0 = np.sqrt(kn / m_eff)
    beta = 0.5 * damping_rate(kn, m_eff, e)
    w = np.sqrt(w0**2 - beta**2)
    t_peak = np.arctan2(w, beta) / w
    return float(v / w * np.exp(-beta * t_peak) * np.sin(w * t_peak))


def undamped_overlap(v: float, kn: float, m_eff: float) -> float:
    """v sqrt(m_eff/kn) [L]: the overlap scale the decks' tolerance bounds."""
    return float(v * np.sqrt(m_eff / kn))


def read_contact_model(rundir: str | Path) -> dict[str, float]:
    """The derived contact model printed by a run (screen.log)."""
    return read_printed(rundir, "CONTACT MODEL")


# the tangential models (decks/common/contact_model.in: tangential)
NO_TANGENTIAL, RESTITUTION_RULE, COULOMB = 0, 1, 2


def model_name(model: dict) -> str:
    """The tangential model of a run's CONTACT MODEL line, in words."""
    kind = int(model.get("tangential", NO_TANGENTIAL))
    if kind == COULOMB:
        return f"Coulomb friction, mu = {model['mu']:g}"
    if kind == RESTITUTION_RULE:
        if model["e_t"] == model["e"] and model["e_t_wall"] == model["e"]:
            return f"the paper's rule, e_t = e = {model['e']:g}"
        return f"tangential restitution e_t = {model['e_t']:g}"
    return "frictionless, e_t = 1"
