"""Tyres: one registry of named laws (:mod:`singletrack.tyres.registry`), the contact protocol
the trim takes (:class:`ContactTyre`: forces and moments at a contact, with a relaxation
length), and the lateral laws of Cain & Perkins (2012) (:class:`TyreModel`, for the simple
steady model; each also serves the trim through :class:`~singletrack.tyres.contact.LateralLawContact`).
"""

from singletrack.tyres.base import SlipSolution, TyreModel
from singletrack.tyres.contact import ContactForces, ContactTyre, LinearContact, NoSlipContact
from singletrack.tyres.laws import ROLAND_LOAD_SENSITIVITY, Idealized, Linear
from singletrack.tyres.named import TYRE_MODEL_NAMES, TyreSpec, tyre_model, tyre_pair
from singletrack.tyres.registry import (
    ALIASES,
    TYRES,
    canonical_name,
    contact_tyre,
    lateral_tyre,
    tyre_names,
)

__all__ = [
    "ALIASES",
    "ROLAND_LOAD_SENSITIVITY",
    "TYRES",
    "TYRE_MODEL_NAMES",
    "ContactForces",
    "ContactTyre",
    "Idealized",
    "Linear",
    "LinearContact",
    "NoSlipContact",
    "SlipSolution",
    "TyreModel",
    "TyreSpec",
    "canonical_name",
    "contact_tyre",
    "lateral_tyre",
    "tyre_model",
    "tyre_names",
    "tyre_pair",
]
