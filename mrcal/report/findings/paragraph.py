"""The findings paragraph: does each conclusion of the paper hold on this run?

Every sentence is computed from the files the stages wrote; nothing is written in advance. A
conclusion whose stage did not run is reported as not checked.
"""

import numpy as np

from mrcal.calibration.fit import PAPER_TARGET as TARGET_FIT  # bound on |X - X_paper| / X_paper
from mrcal.io.output import read_csv, read_json
from mrcal.report.findings.criteria import FINDINGS, MARGINAL

BACKWARD_SHARE = FINDINGS["backward"].bound.limit  # backward whirl below 10 % of the forward


class Unassessable(Exception):
    """A finding whose numbers could not be computed; the message says why."""


def _verdict(flag):
    if flag is None:
        raise Unassessable("its criterion could not be evaluated")
    return "**holds**" if flag else "**does not hold**"


def _number(numbers, key):
    """``numbers[key]`` as a finite float, else :class:`Unassessable` with the recorded reason."""
    value = numbers.get(key) if isinstance(numbers, dict) else None
    if value is None or not np.isfinite(value):
        reason = numbers.get(f"{key}_reason") if isinstance(numbers, dict) else None
        raise Unassessable(reason or f"{key.replace('_', ' ')} could not be computed")
    return float(value)


def _assess(claim, build):
    """The sentence ``build()`` gives, or “claim” **cannot be assessed**: the reason."""
    try:
        return build()
    except Unassessable as why:
        return f"“{claim}” **cannot be assessed**: {why}."
    except (KeyError, TypeError, ValueError, ZeroDivisionError, IndexError) as error:
        return (f"“{claim}” **cannot be assessed**: the stage's results lack what it needs "
                f"({type(error).__name__}: {error}).")


def proportionality(table):
    """Largest relative spread of B / I over the currents at one film thickness (-)."""
    h = np.round(table["film_thickness_m"], 9)
    ratio = table["B_mean_abs_T"] / table["current_A"]
    return max(float(np.ptp(ratio[h == v]) / np.mean(ratio[h == v])) for v in np.unique(h))


def _magnetic(out):
    sentences = []
    induction = out / "calibrate" / "induction.csv"
    table = read_csv(induction) if induction.exists() else None
    calibration = read_json(out / "calibrate" / "calibration.json")
    saturating = bool(calibration) and "linear_range" in calibration
    if table is not None and saturating:
        sentences += _saturating(table, calibration)
    elif table is not None:
        spread = proportionality(table)
        sentences.append(
            f"“B proportional to I” holds by construction here, not as a finding: the "
            f"materials are linear, so one solve at 1 A is scaled to every current (B/I spread "
            f"{spread:.1e}); tests/test_fem.py checks this linearity against separate solves.")
    if calibration and table is not None:
        fit = calibration["fit"]["nonlinear"]
        b_scale = fit["rms_residual"] / float(np.mean(table["B_mean_abs_T"]))
        sentences.append(
            f"“The law B = I/(X1 + X2 h) approximates the FEM induction with good accuracy” "
            f"{_verdict(fit['R2'] > 0.99)}: R² = {fit['R2']:.6f}, rms residual "
            f"{fit['rms_residual']:.2e} T ({100 * b_scale:.2f} % of the mean induction)"
            + (f", on the {fit['n_points']} points within "
               f"{100 * calibration['linear_range']['tolerance']:g} % of the linear model."
               if saturating else "."))
    compare = read_json(out / "compare" / "compare.json")
    if calibration and compare:
        x1 = calibration["X1"] / calibration["paper"]["X1_A_per_T"] - 1
        x2 = calibration["X2"] / calibration["paper"]["X2_A_per_T_m"] - 1
        ok = abs(x1) <= TARGET_FIT and abs(x2) <= TARGET_FIT
        sentences.append(
            f"“The fitted constants reproduce the paper's” {_verdict(ok)} within "
            f"{100 * TARGET_FIT:.0f} %: X1 = {calibration['X1']:.4f} A/T ({100 * x1:+.1f} %), "
            f"X2 = {calibration['X2'] * 1e-3:.4f} A/(T mm) ({100 * x2:+.1f} %), X2 read per mm. "
            "X2 follows from the layout (one film crossing per coil); X1 depends on the assumed "
            "steel path and is not a prediction.")
    return sentences


def _saturating(table, calibration):
    """Findings of a saturating calibration: B against I, and where the paper's law holds."""
    rng = calibration["linear_range"]
    tol = rng["tolerance"]
    spread = proportionality(table)
    deviation = np.abs(table["B_mean_abs_T"] / table["B_linear_reference_T"] - 1)
    thin = table["film_thickness_m"] == table["film_thickness_m"].min()
    top = thin & (table["current_A"] == table["current_A"].max())
    b_top, b_lin = float(table["B_mean_abs_T"][top][0]), float(table["B_linear_reference_T"][top][0])
    held = [f"{current} A: films {1e3 * v['films_in_range_m'][0]:.2f}–"
            f"{1e3 * v['films_in_range_m'][1]:.2f} mm"
            for current, v in rng["per_current_A"].items() if v["films_in_range_m"]]
    failed = [current for current, v in rng["per_current_A"].items()
              if not v["films_in_range_m"]]
    steel = calibration.get("materials", {}).get("steel_curve")
    fluid = calibration.get("materials", {}).get("mr_fluid_curve")
    return [
        f"“B proportional to I” {_verdict(spread <= tol)} with saturating materials (steel "
        f"{steel}, MR fluid {fluid}; a separate Newton solve at every current): at one film "
        f"B/I varies by up to {100 * spread:.0f} % over "
        f"{table['current_A'].min():g}–{table['current_A'].max():g} A; at "
        f"{table['current_A'].max():g} A the {1e3 * table['film_thickness_m'].min():.2f} mm "
        f"film carries {b_top:.3f} T against {b_lin:.3f} T in the linear model "
        f"({100 * (b_top / b_lin - 1):+.0f} %).",
        f"**Where the paper's law holds** (B within {100 * tol:g} % of the linear model with "
        f"each material at its initial mu_r): {rng['points']} of {rng['points_total']} points "
        f"of the sweep, " + ("; ".join(held) if held else "none") + ". It **does not hold** "
        + (f"at {', '.join(failed)} A (largest deviation "
           f"{100 * float(deviation.max()):.0f} %)" if failed else "nowhere else")
        + "; the paper-form X1, X2 of calibration.json are fitted on the points where it "
        "holds, and the run-up uses the tabulated law B(h, I) of the whole sweep."]


def _campbell(out, speed_range):
    critical = read_json(out / "campbell" / "critical_speeds.json")
    if not critical or speed_range is None:
        return []
    low, high = speed_range
    passed = [w for w in critical["forward_rad_per_s"] if low <= w <= high]
    backward = [w for w in critical["backward_rad_per_s"] if low <= w <= high]
    return [
        f"“The rotor passes the critical speeds during the acceleration once, maybe twice” "
        f"{_verdict(1 <= len(passed) <= 2)}: {len(passed)} forward critical speed(s) in the "
        f"run-up range {low:g}–{high:g} rad/s ({', '.join(f'{w:.1f}' for w in passed) or 'none'} "
        f"rad/s) and {len(backward)} backward one(s) "
        f"({', '.join(f'{w:.1f}' for w in backward) or 'none'} rad/s)."]


# --------------------------------------------------------------------------- the run-up findings

VERDICT_TEXT = {"holds": "**holds**", "fails": "**does not hold**", "marginal": "**marginal**",
                None: "**cannot be assessed**"}
SYMBOL = {"holds": "✔", "fails": "✘", "marginal": "≈", None: "?"}

MARGIN_DEFINITION = (
    "**Margin** is the share of the bound left: (bound − measure) / scale for an upper bound, "
    "(measure − bound) / scale for a lower one, the scale being the bound itself, or the 15 % "
    "tolerance for the two control-band findings. 1 is the whole bound left, 0 is on it, below 0 "
    f"the finding fails; within ±{MARGINAL:g} of 0 it is **marginal**, neither holding nor "
    "failing.")


def _run_summary(out):
    summary = read_json(out / "simulate" / "summary.json")
    if not isinstance(summary, dict) or not isinstance(summary.get("findings"), dict):
        return None
    return summary


def _case_labels(summary):
    """The low and the high current's labels ("1 A", "2 A"), from the run's scenario."""
    cases = (summary.get("scenario") or {}).get("cases", {})
    return [cases.get(role, {}).get("label", f"{role} current") for role in ("low", "high")]


def verdict_rows(summary):
    """``(symbol and verdict, claim, measure, value, bound, margin)`` of every run-up finding."""
    numbers = summary["findings"]
    verdicts = summary.get("findings_verdicts") or {}
    margins = summary.get("findings_margins") or {}
    rows = []
    for key, f in FINDINGS.items():
        v, value, margin = verdicts.get(key), numbers.get(f.measure), margins.get(key)
        rows.append((f"{SYMBOL[v]} {VERDICT_TEXT[v]}", f.claim, f.measure_text,
                     "—" if value is None else f"{value:.3g}", f.bound.text(),
                     "—" if margin is None else f"{margin:+.2f}"))
    return tuple(rows)


def _why(key, numbers, labels):
    """One sentence saying why the finding ``key`` fails or is marginal, from the numbers."""
    low, high = labels
    forces = numbers.get("forces") or {}
    um = lambda m: f"{1e6 * m:.0f} µm"  # noqa: E731 -- a short local formatter
    if key == "campbell":
        return (f"the {low} peak comes at "
                f"{numbers['peak_amplitude_speed_low_rad_per_s']:.0f} rad/s, {100 * numbers['peak_vs_campbell']:.0f} % from the critical speed "
                f"{numbers['critical_rad_per_s']:.0f} rad/s: the sweep rate and the films' "
                "damping push an amplitude peak above the natural frequency (its orbit lag "
                "passes 90° at " + (f"{numbers['resonance_speed_rad_per_s']:.0f} rad/s)"
                                    if numbers.get("resonance_speed_rad_per_s") else "no speed)"))
    if key == "amplitude":
        return (f"the {high} films do not hold the rotor back: its peak orbit is "
                f"{numbers['peak_amplitude_ratio_high_to_low']:.2f} times the {low} one")
    if key == "force":
        f_low, f_high = numbers["top_speed_force_low_N"], numbers["top_speed_force_high_N"]
        near = forces.get("high", {}).get("near_critical_transmitted_N")
        held = numbers.get("imbalance_force_critical_N")
        return (f"at the top-speed hold it transmits {f_high:.0f} N at {high} against "
                f"{f_low:.0f} N at {low}: the supercritical rotor spins about its centre of "
                "gravity whatever the current, and the films' yield force adds little to the "
                "springs' force" + (f" (near the critical speed a held rotor transmits m e ω² = "
                                    f"{held:.0f} N; {high} gives {near:.0f} N there)"
                                    if held and near else ""))
    if key in ("control_band", "control_band_vs_high"):
        band = numbers.get("band_peaks_m") or {}
        return (f"within the critical band the controlled peak is {um(band.get('controlled', 0))} "
                f"against {um(band.get('high', 0))} at {high} and {um(band.get('low', 0))} at "
                f"{low}: the current is not yet raised, or its films still slip, where the "
                "rotor resonates")
    if key == "control_overall":
        return (f"the controlled case's largest orbit comes at "
                f"{numbers['controlled_peak_speed_rad_per_s']:.0f} rad/s, "
                + ("inside" if numbers.get("controlled_peak_in_window") else "outside")
                + f" its window, {numbers['control_overall_peak_to_low_peak']:.2f} times the "
                f"{low} peak: every case ends near the supercritical orbit e r²/(r² − 1)")
    if key == "control_away":
        return (f"away from the window the controlled force still differs by "
                f"{100 * numbers['force_difference_controlled_vs_low_away']:.1f} %: the switch "
                "transient has not died out")
    if key == "backward":
        return (f"the backward whirl reaches {100 * numbers['backward_whirl_share']:.1f} % of "
                "the forward one: the supports are anisotropic enough to excite it")
    return ""


def why_sentences(summary):
    """``[(claim, sentence)]``: why each failing or marginal run-up finding fails or is
    marginal (a finding that cannot be assessed gives its reason)."""
    numbers, verdicts = summary["findings"], summary.get("findings_verdicts") or {}
    labels = _case_labels(summary)
    out = []
    for key, f in FINDINGS.items():
        v = verdicts.get(key)
        if v in ("fails", "marginal"):
            try:
                text = _why(key, numbers, labels)
            except (KeyError, TypeError, ValueError) as error:
                text = f"its numbers are incomplete ({type(error).__name__}: {error})"
            out.append((f.claim, f"{text}."))
        elif v is None:
            out.append((f.claim, f"{verdicts.get(f'{key}_reason', 'not computed')}."))
    return out


def _detail(key, numbers, labels):
    """The numbers a finding's sentence gives beside its measure."""
    low, high = labels
    if key == "campbell":
        lag = numbers.get("resonance_speed_rad_per_s")
        return (f"the {low} peak orbit comes at "
                f"{numbers['peak_amplitude_speed_low_rad_per_s']:.1f} rad/s, "
                f"{numbers['critical_rad_per_s']:.1f} rad/s predicted"
                + (f"; supplementary: its orbit lag passes 90° at {lag:.1f} rad/s "
                   f"({100 * numbers['resonance_vs_campbell']:.1f} % from it)" if lag else ""))
    if key == "force":
        return (f"{numbers['top_speed_force_high_N']:.1f} N at {high}, "
                f"{numbers['top_speed_force_low_N']:.1f} N at {low}")
    if key in ("control_band", "control_band_vs_high") and numbers.get("band_peaks_m"):
        band = numbers["band_peaks_m"]
        return (f"band peaks {1e6 * band['low']:.1f} µm ({low}), {1e6 * band['high']:.1f} µm "
                f"({high}), {1e6 * band['controlled']:.1f} µm (controlled)")
    if key == "control_overall":
        return (f"the controlled peak at {numbers['controlled_peak_speed_rad_per_s']:.1f} rad/s, "
                + ("inside" if numbers.get("controlled_peak_in_window") else "outside")
                + " its window")
    return ""


def _runup(out):
    summary = _run_summary(out)
    if summary is None:
        return []
    numbers = summary["findings"]
    verdicts = summary.get("findings_verdicts") or {}
    margins = summary.get("findings_margins") or {}
    labels = _case_labels(summary)

    def sentence(key, f):
        value = _number(numbers, f.measure)     # a missing one gives its recorded reason
        detail = _detail(key, numbers, labels)
        return (f"“{f.claim}” {VERDICT_TEXT[verdicts.get(key)]}: {f.measure_text} = "
                f"{value:.3g} (bound {f.bound.text()}, margin {margins[key]:+.2f})"
                + (f"; {detail}" if detail else "") + ".")
    return [_assess(f.claim, lambda key=key, f=f: sentence(key, f)) for key, f in FINDINGS.items()]


def _section(claim, part):
    """The sentences of ``part()``, or one “cannot be assessed” sentence if its files are bad."""
    result = _assess(claim, part)
    return result if isinstance(result, list) else [result]


def findings(out, speed_range=None):
    """The findings as a list of sentences (Markdown with **bold** verdicts).

    Parameters
    ----------
    out : pathlib.Path
        The run folder holding the stage sub-folders.
    speed_range : (float, float), optional
        Lowest and highest speed of the run-up, rad/s, for the Campbell sentence.
    """
    sentences = []
    for part, claim in ((lambda: _magnetic(out), "The magnetic calibration"),
                        (lambda: _campbell(out, speed_range), "The critical speeds"),
                        (lambda: _runup(out), "The run-up findings")):
        sentences += _section(claim, part)
    return sentences or ["No stage produced results to check the paper's conclusions against."]
