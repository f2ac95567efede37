"""Dynamics: short MR squeeze-film damper force, rigid rotor run-up, Campbell diagram."""

from dynamics.damper import ShortMRDamper
from dynamics.errors import DynamicsError, FilmContactError
from dynamics.law import InductionLaw

__all__ = ["DynamicsError", "FilmContactError", "InductionLaw", "ShortMRDamper"]
