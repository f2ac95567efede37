"""The paper's findings as criteria: each one measure against one bound, with its margin and
verdict (issue 21's table).

The amplitude peak decides them; the 90 degree lag of the low-current orbit
(dynamics.rotor.response.resonance_speed) is reported beside the Campbell finding as a
supplementary number, not as a second verdict. The measures themselves are computed by
:mod:`mrcal.report.findings.numbers`.
"""

import dataclasses

NEAR_CRITICAL = 0.15
"""Half-width of the critical band about the forward critical speed, relative: within it a held
rotor transmits about m e omega^2 (it grows by only 1.15^2 = 1.32 across the band), so the
force finding is judged at the top-speed hold instead, and the control findings compare peaks
inside it."""

MARGINAL = 0.05
"""A finding whose margin lies within +-5 % of its bound is *marginal*: neither holds nor fails."""

SETTLE_TIME = 0.1
"""Time after a current switch left out of the controlled/low-current force comparison, s: five
time constants 1 / (zeta omega_c) of the switch transient (zeta ~ 0.25, 200 rad/s)."""


@dataclasses.dataclass(frozen=True)
class Bound:
    """The bound of one finding: its measure must lie below (or, ``above``, over) ``limit``.

    The margin is the share of the bound left, (limit - measure) / scale (below) or
    (measure - limit) / scale (above): 1 the whole bound, 0 on it, < 0 failed. ``scale`` is the
    limit itself for a ratio or a share, and the tolerance |limit - 1| for a bound that is a
    tolerance about 1 (the two control-band findings, 15 %).
    """

    limit: float
    above: bool = False
    scale: float = None

    def margin(self, value):
        """The share of the bound left by ``value`` (None stays None)."""
        if value is None:
            return None
        scale = abs(self.limit) if self.scale is None else self.scale
        return float(((value - self.limit) if self.above else (self.limit - value)) / scale)

    def text(self):
        return f"{'>' if self.above else '<'} {self.limit:g}"


@dataclasses.dataclass(frozen=True)
class Finding:
    """One of the paper's findings: the claim, the number of
    :func:`~mrcal.report.findings.numbers.finding_numbers` that measures it (``measure``,
    described by ``measure_text``) and its :class:`Bound`."""

    key: str
    claim: str
    measure: str
    measure_text: str
    bound: Bound


FINDINGS = {f.key: f for f in (
    Finding("campbell", "The forward critical speed is passed where the Campbell diagram "
            "predicts", "peak_vs_campbell", "distance of the low-current peak speed from the "
            "forward critical speed (relative)", Bound(0.10)),
    Finding("amplitude", "More current gives a smaller vibration",
            "peak_amplitude_ratio_high_to_low", "peak orbit, high / low current", Bound(1.0)),
    Finding("force", "More current increases the force transmitted into the foundation",
            "top_speed_force_ratio_high_to_low", "largest transmitted force (spring plus damper, "
            "the larger support) over the top-speed hold, high / low current",
            Bound(1.0, above=True)),
    Finding("control_band", "The controlled current keeps the high current's reduction of the "
            "peak at the critical speed", "control_band_share", "share ρ of the high current's "
            f"reduction of the peak within ±{100 * NEAR_CRITICAL:g} % of the critical speed "
            "that the controlled case achieves, (X_low − X_ctrl) / (X_low − X_high)",
            Bound(0.85, above=True, scale=0.15)),
    Finding("control_band_vs_high", "The controlled peak at the critical speed is as small as "
            "the high current's", "control_band_peak_to_high_peak", "controlled peak within the "
            "band / high-current overall peak", Bound(1.15, scale=0.15)),
    Finding("control_overall", "The controlled current gives a smaller vibration than the low "
            "one overall", "control_overall_peak_to_low_peak", "controlled overall peak / "
            "low-current overall peak", Bound(1.0)),
    Finding("control_away", "Away from the window the controlled force is the low-current one",
            "force_difference_controlled_vs_low_away", "largest relative difference of the "
            "transmitted force from the low-current case away from the window (where the latter "
            "exceeds 10 % of its peak)", Bound(0.10)),
    Finding("backward", "The counter-rotating critical speed has no influence on the vibration",
            "backward_whirl_share", "largest backward whirl component of the low-current orbit "
            "/ largest forward one", Bound(0.10)),
)}
"""The findings in the order of the report, by key."""


def verdict(margin):
    """"holds", "fails" or "marginal" (``|margin|`` < :data:`MARGINAL`); None without one."""
    if margin is None:
        return None
    if abs(margin) < MARGINAL:
        return "marginal"
    return "holds" if margin > 0 else "fails"


def margins(numbers):
    """``{finding key: margin}`` of the numbers of
    :func:`~mrcal.report.findings.numbers.finding_numbers` (see :class:`Bound`)."""
    return {k: f.bound.margin(numbers.get(f.measure)) for k, f in FINDINGS.items()}


def verdicts(numbers):
    """``{finding key: "holds" | "fails" | "marginal" | None}``, with ``<key>_reason`` beside a
    None (the reason its measure could not be computed)."""
    out = {}
    for key, margin in margins(numbers).items():
        out[key] = verdict(margin)
        if margin is None:
            measure = FINDINGS[key].measure
            out[f"{key}_reason"] = numbers.get(f"{measure}_reason", f"{measure} was not computed")
    return out
