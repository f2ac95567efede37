"""The resolved scenario: every object a set of run-ups needs, built once from the configuration.

:func:`mrcal.config.schema.dynamics.build_scenario` builds a :class:`Scenario` from a study and
an induction law; the stages, the studies, the optimiser and the findings then take the scenario
and never read a physics key of the configuration again (what they would re-derive is here, once:
the speed range of the profile, whether a film can stick, the current cases by role with their
display labels). ``mrcal simulate`` writes :meth:`Scenario.summary` into ``summary.json``, and the
report reads it back from there.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from dynamics.summary import plain

# the roles of the current cases, in the order the paper shows them
ROLES = ("low", "high", "controlled", "time_table")
PAPER_ROLES = ("low", "high", "controlled")


@dataclasses.dataclass(frozen=True)
class CurrentCase:
    """One current case of a scenario.

    Parameters
    ----------
    role : str
        ``"low"``, ``"high"``, ``"controlled"`` or ``"time_table"``: the case's name in every
        output (``case_<role>.csv``, ``summary.json``'s ``cases``).
    label : str
        The case as a reader sees it: ``"1 A"``, ``"2 A"``, ``"controlled"``, ``"time table"``.
    profile : CurrentProfile
        The commanded coil current I(t, omega), A (:mod:`dynamics.rotor.profiles`).
    """

    role: str
    label: str
    profile: Any

    def summary(self) -> dict:
        """``{"role", "label", "profile"}``, JSON-ready."""
        return {"role": self.role, "label": self.label, "profile": plain(self.profile)}


@dataclasses.dataclass(frozen=True)
class CurrentLevels:
    """The current levels the configuration sets, A, whichever cases run.

    Parameters
    ----------
    low, high : float
        The low and the high constant current, A (low < high).
    maximum : float
        The coil's largest admissible current, A (``geometry.max_current_A``).
    schedule : CurrentVsSpeed
        The controlled case's current against speed, whether or not that case runs (the
        optimiser starts from it).
    """

    low: float
    high: float
    maximum: float
    schedule: Any = None

    def summary(self) -> dict:
        return {"low_A": self.low, "high_A": self.high, "maximum_A": self.maximum,
                "schedule": plain(self.schedule)}


@dataclasses.dataclass(frozen=True)
class Scenario:
    """Everything a set of run-ups needs, built and checked from a study.

    Parameters
    ----------
    rotor : dynamics.RigidRotor
    damper : dynamics.ShortMRDamper
        The damper at both supports, with its induction law, rheology and yield-stress law.
    speed : SpeedProfile
        omega(t), rad/s (:mod:`dynamics.rotor.profiles`).
    end_time : float
        Simulated time of each run-up, s.
    cases : Mapping[str, CurrentCase]
        The cases to run, by role, in run order.
    levels : CurrentLevels
        The low, high and largest currents, A.
    settings : dynamics.IntegratorSettings
    bearing_stiffness : float
        Stiffness of a locked damper's rolling bearing, N/m (the locked Campbell diagram).
    campbell_speeds : ndarray, shape (n,)
        Speeds of the Campbell diagram, rad/s.
    min_film : float
        Thinnest film a run-up may reach before it stops as contact, m.
    drive : dynamics.coil.CoilDrive or None
        The coil's R-L drive (``current.dynamics = 'rl'``); None: the current follows the
        command at once.
    time_scale : float
        Factor on every time of the profiles (0.25 with ``--quick``, else 1).
    """

    rotor: Any
    damper: Any
    speed: Any
    end_time: float
    cases: Mapping[str, CurrentCase]
    levels: CurrentLevels
    settings: Any
    bearing_stiffness: float
    campbell_speeds: np.ndarray
    min_film: float
    drive: Any = None
    time_scale: float = 1.0

    # ------------------------------------------------------------------ derived facts

    @property
    def law(self) -> Any:
        """The induction law B(h, I) of the damper."""
        return self.damper.law

    @property
    def currents(self) -> dict:
        """``{role: current profile}`` of the cases, in run order."""
        return {role: case.profile for role, case in self.cases.items()}

    @property
    def labels(self) -> dict:
        """``{role: display label}`` of the cases."""
        return {role: case.label for role, case in self.cases.items()}

    @property
    def speed_range(self) -> tuple:
        """(lowest, highest) speed the run-up reaches, rad/s: the profile's own range (a table
        that stops at 250 rad/s never reaches a critical speed above it)."""
        low, high = self.speed.speed_range(self.end_time)
        return float(low), float(high)

    @property
    def can_stick(self) -> bool:
        """Whether a film can stick (a rheology with a rigid plug, the exact Bingham film): the
        run-ups then take the event-driven stick-slip integrator."""
        return bool(getattr(self.damper.rheology, "sticks", False))

    @property
    def thinnest_film(self) -> float:
        """The film thickness at which a run-up stops as contact, m."""
        return self.min_film

    @property
    def has_paper_cases(self) -> bool:
        """Whether the low, high and controlled cases all run (the paper's findings need them)."""
        return all(role in self.cases for role in PAPER_ROLES)

    def fluid_summary(self) -> dict:
        """What the fluid's yield-stress law gives, whatever law it is (a report cannot evaluate
        a user's law from its name): tau_y at 0.5 T, and B and tau_y at the concentric film for
        the low and the high current."""
        stress, law, c = self.damper.yield_stress, self.damper.law, self.damper.clearance
        currents = [self.levels.low, self.levels.high]
        inductions = [float(law.B(c, i)) for i in currents]
        return {"yield_stress_at_half_tesla_Pa": float(stress.tau_y(np.array(0.5))),
                "concentric_film": {
                    "current_A": currents, "induction_T": inductions,
                    "yield_stress_Pa": [float(stress.tau_y(np.array(b))) for b in inductions]}}

    def summary(self) -> dict:
        """The scenario as JSON data (SI, units in the keys): what ``summary.json`` records
        and the report reads back."""
        low, high = self.speed_range
        return {"rotor": plain(self.rotor), "damper": plain(self.damper),
                "speed": plain(self.speed), "end_time_s": self.end_time,
                "time_scale": self.time_scale,
                "speed_range_rad_per_s": [low, high],
                "cases": {role: case.summary() for role, case in self.cases.items()},
                "current_levels": self.levels.summary(), "integrator": plain(self.settings),
                "bearing_stiffness_N_per_m": self.bearing_stiffness,
                "campbell_max_speed_rad_per_s": float(self.campbell_speeds[-1]),
                "campbell_points": int(self.campbell_speeds.size),
                "min_film_m": self.min_film, "can_stick": self.can_stick,
                "fluid": self.fluid_summary(),
                **({"drive": plain(self.drive)} if self.drive is not None else {})}
