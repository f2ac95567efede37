"""The study report: ``report.md`` and a self-contained ``report.html`` in the run folder.

Everything in it is read back from the stage folders, so the report shows exactly what the
stages wrote; the findings and the caveats are generated from those numbers. Order: the verdict
block (one line per finding, why each failing one fails, the fitted constants, the critical
speeds and the peaks), contents, findings, caveats, the figures in the paper's order (figs.
4-18, then the overlay and the orbits), the files of the run, the stages, and the configuration
at the end, collapsed.
"""

import dataclasses
import datetime
import logging
import os
from pathlib import Path

import numpy as np

from mrcal import __version__
from mrcal.io.output import read_csv, read_json, save_figure, write_text
from mrcal.report.findings import paragraph as findings_module
from mrcal.report.coil_section import coil_blocks
from mrcal.report.inductance_section import axisymmetric_blocks, inductance_blocks
from mrcal.report.document import (Contents, Details, Figure, Finding, Heading, Links, Paragraph,
                                   Table, to_html, to_markdown)

log = logging.getLogger("mrcal")

REPORT_FOLDER = "report"  # figures drawn by the report itself (fig. 10), beside the stages'

# The commercial MR fluid of the k_tau caveat: the built-in LORD MRF-132DG yield-stress curve
# (dynamics.film.yield_stress names its source), compared at dynamics.example's induction
COMMERCIAL_SOURCE = "LORD MRF-132DG's yield-stress curve, dynamics/film/yield_stress.py"

# Knees of the B-H curves, T, above which the paper's linear model (constant mu_r) overestimates
# the permeability: low-carbon steel (AISI 1010/1018 B-H curves, e.g. ASM Handbook vol. 2,
# "Magnetically soft materials") bends at about 1.5 T; MRF-132DG's B-H curve (product bulletin
# above) leaves its linear part at about 0.5 T.
KNEE_T = {"steel": 1.5, "mr_fluid": 0.5}
MATERIAL_NAME = {"steel": "steel", "mr_fluid": "MR fluid"}


@dataclasses.dataclass(frozen=True)
class PaperFigure:
    """One figure of the report: its anchor, the file (relative to the run folder), caption."""

    anchor: str
    file: str
    caption: str


def paper_figures(labels):
    """The report's figures in the paper's order; ``labels`` are ``{case role: label}`` of the
    run-up cases (the files are named by role, the captions by label)."""
    low, high = labels.get("low", "low current"), labels.get("high", "high current")
    figures = [
        PaperFigure("fig4", "mesh/mesh.png", "Paper fig. 4: the damper cross-section, its "
                    "named regions and the P2 triangle mesh."),
        PaperFigure("fig4-film", "mesh/mesh_film_zoom.png",
                    "Element layers across the film at the end of the damper."),
        PaperFigure("fig5", "calibrate/flux_concentric_1A.png",
                    "Paper fig. 5: flux lines (A_z contours) and |B|, concentric, 1 A."),
        PaperFigure("fig6", "calibrate/flux_eccentric_2A.png",
                    "Paper fig. 6: flux lines and |B| at the extreme eccentric position, 2 A."),
        PaperFigure("fig7", "calibrate/flux_film_zoom_2A.png",
                    "Paper fig. 7: |B| in the thinnest film at 2 A over its whole length "
                    "(radial axis stretched; colours from 0 to twice the film mean): the field "
                    "is almost homogeneous along it."),
        PaperFigure("fig7-line", "calibrate/film_midline_2A.png",
                    "|B| along the mid-line of both films at the extreme position, 2 A."),
        PaperFigure("fig8", "calibrate/fig8_induction_vs_film.png",
                    "Paper fig. 8: mean film induction against film thickness, per current."),
        PaperFigure("fig9", "calibrate/fig9_fit.png",
                    "Paper fig. 9: FEM points, the fitted law and the paper's law (X2 read per "
                    "mm)."),
        PaperFigure("saturation", "calibrate/saturation_map_2A.png",
                    "Nonlinear materials only: |B| over the knee of each B–H curve at the extreme "
                    "position, 2 A; red: above 90 % of the knee (saturated)."),
        PaperFigure("b-of-i", "calibrate/induction_vs_current.png",
                    "Nonlinear materials only: B(I) at the nominal film, the linear model "
                    "against the saturating FEM and its tabulated law, with the knees."),
        PaperFigure("bh-curves", "calibrate/bh_curves.png",
                    "Nonlinear materials only: the B–H curves solved, each with its initial "
                    "permeability (the linear model) and its knee (secant mu_r halved)."),
        PaperFigure("b-at-run", f"{REPORT_FOLDER}/saturation_at_run_currents.png",
                    "Nonlinear materials only: the run-up's currents on the calibration: B(I) at "
                    "the run-up clearance (log axes), and B(h) at those currents for the linear "
                    "model and the saturating law, each on its own y-axis."),
        PaperFigure("axisymmetric", "calibrate/induction_planar_vs_axisymmetric.png",
                    "fem.formulation = \"axisymmetric\": B(h) of the planar eccentric sweep "
                    "and of the concentric sweeps over the clearance, planar and "
                    "axisymmetric, with the fitted laws."),
        PaperFigure("inductance", "calibrate/inductance_vs_clearance.png",
                    "fem.formulation = \"axisymmetric\": the coil's inductance against the "
                    "clearance, whole ring."),
        PaperFigure("fig10", f"{REPORT_FOLDER}/fig10_rotor.png",
                    "Paper fig. 10: the rotor drawn from the configuration: centre of gravity, "
                    "supports B1 and B2 at their positions, cage springs and MR dampers."),
        PaperFigure("fig11", "simulate/speed.png", "Paper fig. 11: rotor speed against time."),
        PaperFigure("fig12", "campbell/campbell.png",
                    "Paper fig. 12: Campbell diagram on the cage springs, with the forward and "
                    "backward critical speeds."),
        PaperFigure("fig13", "simulate/displacement_low.png",
                    f"Paper fig. 13: horizontal displacement of the rotor centre, {low}."),
        PaperFigure("fig14", "simulate/displacement_high.png",
                    f"Paper fig. 14: horizontal displacement of the rotor centre, {high}."),
        PaperFigure("fig15", "simulate/transmitted_force_B2_low.png",
                    f"Paper fig. 15: damping force through damper B2, {low} (grey: the total "
                    "force into the foundation there, cage spring plus damper)."),
        PaperFigure("fig16", "simulate/transmitted_force_B2_high.png",
                    f"Paper fig. 16: damping force through damper B2, {high} (grey: the total)."),
        PaperFigure("fig17", "simulate/current_vs_speed.png",
                    "Paper fig. 17: coil current against speed, every case."),
        PaperFigure("fig18", "simulate/displacement_controlled.png",
                    "Paper fig. 18: horizontal displacement, controlled current."),
        PaperFigure("force-controlled", "simulate/transmitted_force_B2_controlled.png",
                    "Damping force through damper B2 and the total, controlled current (no "
                    "figure in the paper)."),
        PaperFigure("overlay", "simulate/overlay.png",
                    "All cases at a glance: orbit radius and transmitted force against speed."),
        PaperFigure("orbits", "simulate/orbits.png",
                    "Journal orbits (y–z) over one revolution before, at and after the forward "
                    "critical speed, every case on one scale."),
    ]
    return figures


# Which figure shows each finding: a phrase of its quoted conclusion -> figure anchor.
FINDING_FIGURES = (
    ("proportional to I", "fig8"), ("approximates the FEM induction", "fig9"),
    ("fitted constants", "fig9"), ("passes the critical speeds", "fig12"),
    # the run-up findings (mrcal.report.findings.FINDINGS)
    ("passed where the Campbell", "overlay"), ("More current gives a smaller", "fig13"),
    ("force transmitted into the foundation", "fig16"), ("controlled", "fig18"),
    ("Away from the window", "fig18"), ("counter-rotating", "orbits"),
)


def finding_target(sentence, anchors):
    """The anchor of the figure that shows ``sentence``, if the report has that figure."""
    for phrase, anchor in FINDING_FIGURES:
        if phrase in sentence and anchor in anchors:
            return anchor
    return ""


def _fmt(value, digits=4):
    if isinstance(value, float):
        return f"{value:.{digits}g}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_fmt(v, digits) for v in value) + "]"
    return str(value)


# --------------------------------------------------------------------------- findings, caveats


def _verdict_blocks(out):
    """The answer first: one line per run-up finding (verdict, measure, bound, margin), why each
    failing or marginal one fails, then the fitted constants, the critical speeds and the peaks
    of every case."""
    summary = findings_module._run_summary(out)
    blocks = [Heading("Verdict", 2, "verdict")]
    if summary is None:
        return blocks + [Paragraph("No run-up findings: the simulate stage did not run, or "
                                   "not with the three cases (low, high, controlled current).")]
    blocks += [Paragraph(findings_module.MARGIN_DEFINITION),
               Table(("verdict", "claim", "measure", "value", "bound", "margin"),
                     findings_module.verdict_rows(summary))]
    why = findings_module.why_sentences(summary)
    if why:
        blocks.append(Paragraph("**Why:** " + " ".join(f"“{claim}”: {text}"
                                                      for claim, text in why)))
    compare = read_json(out / "compare" / "compare.json")
    if compare:
        blocks.append(Table(("quantity", "unit", "fitted", "paper", "difference"),
                            _compare_rows(compare)))
    campbell = read_json(out / "campbell" / "critical_speeds.json") or summary.get(
        "critical_speeds")
    if campbell:
        blocks.append(Paragraph(critical_text(campbell)))
    blocks.append(force_table(summary))
    return blocks


def case_label(summary, role):
    """The label the run's scenario gives the case ``role`` ("1 A"), else the role itself."""
    cases = (summary.get("scenario") or {}).get("cases", {})
    return cases.get(role, {}).get("label", role)


def force_table(summary):
    """Peak orbit and peak force of each case, and the damper force at B2 beside the total
    transmitted force near the critical speed and at top speed (the paper's figs. 15-16)."""
    forces = summary["findings"].get("forces") or {}
    rows = []
    for role, case in summary["cases"].items():
        f = forces.get(role, {})
        cells = [f.get(k) for k in ("near_critical_damper_B2_N", "near_critical_transmitted_N",
                                    "top_speed_damper_B2_N", "top_speed_transmitted_N")]
        rows.append((case_label(summary, role), f"{1e6 * case['peak_amplitude_m']:.1f}",
                     f"{case['peak_amplitude_speed_rad_per_s']:.1f}",
                     f"{case['peak_transmitted_force_N']:.1f}",
                     *("" if c is None else f"{c:.1f}" for c in cells)))
    return Table(("case", "peak orbit [µm]", "at [rad/s]", "peak force [N]",
                  "damper B2 near critical [N]", "total near critical [N]",
                  "damper B2 at top speed [N]", "total at top speed [N]"), tuple(rows))


def _compare_rows(compare):
    return tuple((r["quantity"], r["unit"], f"{r['fitted']:.4f}", f"{r['paper']:.4f}",
                  f"{100 * r['relative_difference']:+.1f} %") for r in compare["rows"])


def scenario_of_run(out, study):
    """The resolved scenario of the run in ``out`` (:meth:`mrcal.Scenario.summary`), as
    ``mrcal simulate`` recorded it in simulate/summary.json; for a run without run-ups, the
    scenario the configuration resolves to."""
    recorded = (read_json(out / "simulate" / "summary.json") or {}).get("scenario")
    if recorded:
        return recorded
    from mrcal.config.schema.dynamics import resolved_scenario
    return resolved_scenario(study).summary()


def _finding_blocks(out, scenario, anchors):
    speed_range = tuple(scenario["speed_range_rad_per_s"])
    return [Heading("Findings", 2, "findings"),
            *[Finding(t, finding_target(t, anchors))
              for t in findings_module.findings(out, speed_range)]]


def peak_induction(calibration):
    """``{material: largest |B| (T)}`` from calibration.json's ``peak_B_T``, or None.

    ``peak_B_T`` may map materials to teslas, or positions/currents to such maps; the largest
    value of each material over all of them is returned.
    """
    peaks = {}

    def collect(node):
        if isinstance(node, dict):
            for key, value in node.items():
                if isinstance(value, (int, float)) and not isinstance(value, bool):
                    peaks[key] = max(peaks.get(key, 0.0), float(value))
                else:
                    collect(value)
        elif isinstance(node, list):
            for value in node:
                collect(value)

    collect((calibration or {}).get("peak_B_T"))
    return peaks or None


def saturation_caveat(calibration, study):
    """The sentence comparing the peak |B| in steel and film with the knees of their B-H curves."""
    if (calibration or {}).get("materials", {}).get("model") == "nonlinear":
        return nonlinear_caveat(calibration)
    linear = "linear materials (constant mu_r, the paper's model)"
    peaks = peak_induction(calibration)
    knees = ", ".join(f"{MATERIAL_NAME[name]} {knee:g} T" for name, knee in KNEE_T.items())
    if peaks is None:
        return (f"**Saturation** not checked: calibration.json carries no peak |B| per material "
                f"(`peak_B_T`), so this report does not compare the field with the knees of the "
                f"B–H curves ({knees}); the calibration used {linear}. The colour bars of figs. "
                f"5–7 state the largest element-mean |B| of each field.")
    parts = []
    for name, knee in KNEE_T.items():
        if name in peaks:
            ratio = peaks[name] / knee
            state = ("above the knee: the linear model overestimates the permeability there"
                     if ratio > 1 else "below the knee")
            parts.append(f"{MATERIAL_NAME[name]} peak |B| = {peaks[name]:.2f} T against a knee "
                         f"of {knee:g} T ({100 * ratio:.0f} %, {state})")
    return (f"**Saturation** ({linear}, largest value over every position at the highest current): "
            + "; ".join(parts) + ".")


def nonlinear_caveat(calibration):
    """The saturation sentence of a calibration with B-H curves (materials.model nonlinear)."""
    peaks, m = peak_induction(calibration) or {}, calibration["materials"]
    knees = calibration.get("knee_B_T", {})
    parts = [f"{MATERIAL_NAME[name]} ({m.get(name + '_curve')}) peak |B| = {peaks[name]:.2f} T"
             + (f", knee {knees[name]:.2f} T" if name in knees else "")
             for name in MATERIAL_NAME if name in peaks]
    mu = m.get("mu_r_initial", {})
    return (f"**Saturation** (nonlinear B–H curves, solved by Newton's method at every current; "
            f"largest value over the sweep): " + "; ".join(parts) + ". Initial relative "
            f"permeabilities: steel {mu.get('steel', float('nan')):.0f}, MR fluid "
            f"{mu.get('mr_fluid', float('nan')):.2f} (the paper's 2000 and 5): the linear model "
            "the saturating one is compared with uses these. The figures are in the section "
            "Saturation below.")


def fluid_caveat(scenario):
    """The sentence describing the fluid the run used, from its scenario (summary.json's
    ``scenario``, :meth:`mrcal.Scenario.summary`): its yield-stress law (for the paper's
    tau_y = k_tau B^2, against commercial fluids), its viscosity and the yield stresses the
    run-up's law gives at the concentric film, as the run recorded them."""
    damper, fluid = scenario["damper"], scenario["fluid"]
    law, half = damper["yield_stress"], fluid["yield_stress_at_half_tesla_Pa"]
    if law.get("kind") == "QuadraticYieldStress":
        text = _quadratic_fluid(law["k_tau_Pa_per_T2"])
    elif law.get("kind") == "TabulatedYieldStress":
        b, tau = law["inductions_T"], law["stresses_Pa"]
        text = (f"**Fluid:** yield-stress law {law['name']} (τ_y(B) tabulated on {len(b)} rows, "
                f"linear between them: {half / 1e3:.3g} kPa at 0.5 T, {tau[-1] / 1e3:.3g} kPa "
                f"from {b[-1]:g} T on, where it saturates)")
        text += (", the published curve of a commercial fluid (dynamics/film/yield_stress.py "
                 "names its source)." if law["name"] == "MRF-132DG" else ".")
    else:                                  # a user's law (mrcal.plugins): its recorded values
        text = (f"**Fluid:** yield-stress law {law.get('name', law.get('kind'))} (a plug-in: "
                f"{half / 1e3:.3g} kPa at 0.5 T).")
    text += f" Plastic viscosity {damper['viscosity_Pa_s']:.3g} Pa s."
    film = fluid["concentric_film"]
    stresses = [f"{tau:.3g} Pa at {i:g} A"
                for i, tau in zip(film["current_A"], film["yield_stress_Pa"])]
    return text + (f" At the concentric film (c = {1e3 * damper['clearance_m']:g} mm) the law "
                   f"of the run-up gives a yield stress of {' and '.join(stresses)}.")


def _quadratic_fluid(k_tau):
    from dynamics.example import COMPARISON_INDUCTION_T, commercial_k_tau
    commercial = commercial_k_tau()
    if k_tau <= 0:
        against = "no yield stress at all (a Newtonian film), unlike"
    elif k_tau < 0.9 * commercial:
        against = f"about {commercial / k_tau:.0f} times weaker than"
    elif k_tau > 1.1 * commercial:
        against = f"about {k_tau / commercial:.1f} times stronger than"
    else:
        against = "about as strong as"
    return (f"**Fluid:** k_tau = {k_tau:.3g} Pa/T² (τ_y = k_tau B²), {against} a commercial "
            f"fluid at {COMPARISON_INDUCTION_T:g} T (τ_y / B² = {commercial:.3g} Pa/T² there, "
            f"from {COMMERCIAL_SOURCE}).")


def criteria_rows(summary):
    """``(finding, criterion)`` rows: the bound each verdict is judged by."""
    f = findings_module
    rows = [("B proportional to I", "linear materials: not judged, exact by construction; "
             "B-H curves: B/I spread over the currents at one film <= 2 %"),
            ("the law approximates the FEM induction", "R² of the nonlinear fit > 0.99"),
            ("the fitted constants reproduce the paper's",
             f"abs(X − X_paper) / X_paper ≤ {100 * f.TARGET_FIT:.0f} % for X1 and for X2"),
            ("the rotor passes the critical speeds once, maybe twice",
             "1 or 2 forward critical speeds of the Campbell diagram inside the ramp"),
            ("the counter-rotating critical speed has no influence",
             f"backward whirl component < {100 * f.BACKWARD_SHARE:.0f} % of the largest forward "
             "one")]
    if (summary or {}).get("findings_verdicts"):
        rows += [(f"run-up: {x.claim}", f"{x.measure_text} {x.bound.text()}")
                 for x in f.FINDINGS.values()]
    return tuple(rows)


def assumed_rows(study):
    """``(key, value, reason)`` of every value the paper does not give (source "assumed")."""
    rows = []
    for section, params in study.schema.items():
        canonical = study.canonical([section])[section]
        for name, param in params.items():
            if param.source == "assumed":
                key = param.key(name)
                rows.append((f"`{section}.{key}`", _fmt(canonical[key]), param.doc))
    return tuple(rows)


def _caveat_blocks(out, study, scenario):
    calibration = read_json(out / "calibrate" / "calibration.json")
    summary = read_json(out / "simulate" / "summary.json")
    assumed = assumed_rows(study)
    return [Heading("Caveats", 2, "caveats"),
            Paragraph(saturation_caveat(calibration, study)),
            Paragraph(fluid_caveat(scenario)),
            Heading("Criteria of the findings", 3, "criteria"),
            Table(("finding", "criterion"), criteria_rows(summary)),
            Heading("Assumed values", 3, "assumed"),
            Paragraph(f"{len(assumed)} values are our assumptions: the paper does not give them. "
                      "Each with its reason (as `mrcal config show`):"),
            Details(f"{len(assumed)} assumed values and their reasons",
                    (Table(("key", "value", "reason"), assumed),))]


# --------------------------------------------------------------------------- figures


SATURATION_FIGURES = ("bh-curves", "saturation", "b-of-i", "b-at-run")


def _figure_blocks(out, figures, scenario=None):
    """Figure blocks of the files that exist, with the tables the text refers to."""
    present = [f for f in figures if (out / f.file).exists()]
    by_anchor = {f.anchor: Figure(out / f.file, f.caption, f.anchor) for f in present}
    saturation = (("Saturation", "sec-saturation", SATURATION_FIGURES,
                   lambda out: saturation_blocks(out, scenario)),) \
        if any(a in by_anchor for a in SATURATION_FIGURES) else ()
    sections = (
        ("Mesh and cross-section", "sec-mesh", ("fig4", "fig4-film"), _mesh_text),
        ("Magnetic field", "sec-field", ("fig5", "fig6", "fig7", "fig7-line"), None),
        ("B(h) table", "sec-bh", ("fig8",), _bh_blocks),
        ("Fit against the paper", "sec-fit", ("fig9", "axisymmetric", "inductance"),
         _fit_blocks),
        *saturation,
        ("Rotor", "sec-rotor", ("fig10", "fig11"), None),
        ("Campbell diagram", "sec-campbell", ("fig12",), _campbell_blocks),
        ("Run-up", "sec-runup", ("fig13", "fig14", "fig15", "fig16", "fig17", "fig18",
                                 "force-controlled", "overlay", "orbits"), _peak_blocks),
    )
    blocks = [Heading("Figures", 2, "figures")]
    for title, anchor, anchors, text in sections:
        blocks.append(Heading(title, 3, anchor))
        blocks += text(out) if text else []
        blocks += [by_anchor[a] for a in anchors if a in by_anchor]
    known = {f.file for f in figures}
    others = sorted(p for p in out.glob("*/*.png")
                    if Path(os.path.relpath(p, out)).as_posix() not in known)
    if others:
        blocks.append(Heading("Other figures", 3, "sec-other"))
        blocks += [Figure(p, p.stem.replace("_", " ")) for p in others]
    return blocks


def saturation_blocks(out, scenario=None):
    """The saturation story's text: the curves and their knees, where the steel saturates, and
    what the run-up's currents give at its clearance (from calibration.json and its law)."""
    path = out / "calibrate" / "calibration.json"
    record = read_json(path) or {}
    knees, mu = record.get("knee_B_T", {}), record.get("materials", {}).get("mu_r_initial", {})
    if not knees:
        return []
    curves = "; ".join(
        f"{MATERIAL_NAME[name]} `{record['materials'].get(name + '_curve')}`: initial mu_r "
        f"{mu.get(name, float('nan')):.4g}, knee {knees[name]:.3g} T"
        for name in MATERIAL_NAME if name in knees)
    text = (f"The B–H curves solved: {curves} (the knee is the lowest B where the secant "
            "permeability B/(mu0 H) has fallen to half its initial value). The paper's linear "
            "model is each curve's initial slope; below the knees both agree, above them the "
            "saturating FEM gives less induction than the linear model.")
    if scenario is not None:
        from dynamics.film.law import InductionLaw
        from mrcal.report.calibration_figures import run_currents
        law, c = InductionLaw.from_json(path), scenario["damper"]["clearance_m"]
        currents = run_currents(scenario)
        fluid = knees.get("mr_fluid")
        at = ", ".join(f"{i:g} A: {float(law.B(c, i)):.3g} T"
                       + (f" ({100 * float(law.B(c, i)) / fluid:.0f} % of the fluid's knee)"
                          if fluid else "") for i in currents)
        text += (f" The run-up holds the currents {', '.join(f'{i:g} A' for i in currents)}"
                 f"; at its clearance of {c * 1e3:g} mm the law gives {at}.")
    return [Paragraph(text)]


def _mesh_text(out):
    mesh = read_json(out / "mesh" / "mesh.json")
    if not mesh:
        return []
    return [Paragraph(f"{mesh['elements']} P2 triangles, {mesh['nodes']} vertices, "
                      f"{mesh['dofs_P2']} unknowns; film layers {mesh['film_layers']}.")]


def _bh_blocks(out):
    folder = out / "calibrate"
    blocks = []
    calibration = read_json(folder / "calibration.json")
    if calibration:
        blocks.append(Paragraph(f"Averaging: {calibration.get('averaging', '?')}."))
    path = folder / "induction.csv"
    if path.exists():
        blocks.append(induction_table(read_csv(path)))
    return blocks


def induction_table(table):
    """Mean film |B| per thickness (rows) and current (columns)."""
    h, current, b = table["film_thickness_m"], table["current_A"], table["B_mean_abs_T"]
    currents = np.unique(current)
    rows = []
    for thickness in np.unique(np.round(h, 9)):
        at = np.isclose(h, thickness, rtol=0, atol=1e-9)
        cells = [f"{1e3 * thickness:.3f}"]
        for i in currents:
            pick = at & np.isclose(current, i)
            cells.append(f"{b[pick].mean():.4f}" if pick.any() else "")
        rows.append(tuple(cells))
    header = ("film h [mm]", *(f"mean B at {i:g} A [T]" for i in currents))
    return Table(header, tuple(rows))


def _fit_blocks(out):
    blocks = []
    compare = read_json(out / "compare" / "compare.json")
    if compare:
        blocks.append(Table(("quantity", "unit", "fitted", "paper", "difference"),
                            _compare_rows(compare)))
        blocks.append(Paragraph(f"Unit reading of X2: {compare['x2_reading']}."))
    calibration = read_json(out / "calibrate" / "calibration.json")
    text = _fit_statistics(calibration) if calibration else ""
    return blocks + ([Paragraph(text)] if text else []) + inductance_blocks(
        calibration or {}) + axisymmetric_blocks(calibration or {})


def _fit_statistics(calibration):
    parts = []
    for name, fit in calibration.get("fit", {}).items():
        if isinstance(fit, dict) and "R2" in fit:
            ci1, ci2 = fit.get("X1_ci95_A_per_T"), fit.get("X2_ci95_A_per_T_m")
            text = f"{name}: R² = {fit['R2']:.5f}"
            if ci1 and ci2:
                text += (f", X1 95 % CI [{ci1[0]:.4f}, {ci1[1]:.4f}] A/T, X2 95 % CI "
                         f"[{1e-3 * ci2[0]:.4f}, {1e-3 * ci2[1]:.4f}] A/(T mm)")
            parts.append(text)
    return "Fit statistics: " + "; ".join(parts) + "." if parts else ""


def _campbell_blocks(out):
    campbell = read_json(out / "campbell" / "critical_speeds.json")
    return [Paragraph(critical_text(campbell))] if campbell else []


def critical_text(campbell):
    """The critical speeds on the cage springs and with locked dampers, rad/s and rpm."""
    def speeds(key):
        values = campbell.get(key, [])
        return ", ".join(f"{w:.1f} rad/s ({30 * w / np.pi:.0f} rpm)" for w in values) or "none"

    return (f"Critical speeds on the cage springs: forward {speeds('forward_rad_per_s')}, "
            f"backward {speeds('backward_rad_per_s')}. With the dampers locked "
            f"({campbell.get('locked_means', 'rigid supports')}): forward "
            f"{speeds('locked_forward_rad_per_s')}, backward "
            f"{speeds('locked_backward_rad_per_s')}.")


def _peak_blocks(out):
    summary = read_json(out / "simulate" / "summary.json")
    if not summary:
        return []
    return [Paragraph("Peaks of each case. The force into the foundation is given at both "
                      "supports (B1 and B2, magnitude of the y–z force); the force figures "
                      "show B2."), peak_table(out / "simulate", summary),
            *coil_blocks(summary)]


def support_peak(columns, support):
    """Largest transmitted force magnitude at ``support`` (N) and the speed there (rad/s)."""
    force = np.hypot(columns[f"transmitted_force_y_{support}_N"],
                     columns[f"transmitted_force_z_{support}_N"])
    i = int(np.argmax(force))
    return float(force[i]), float(columns["omega_rad_per_s"][i])


def peak_table(folder, summary):
    """Peak orbit, and peak transmitted force at B1 and at B2, of every case."""
    rows = []
    for name, case in summary.get("cases", {}).items():
        path = folder / f"case_{name}.csv"
        cells = [case_label(summary, name)]
        if "peak_amplitude_m" in case:
            cells += [f"{case['peak_amplitude_m'] * 1e6:.1f}",
                      f"{case['peak_amplitude_speed_rad_per_s']:.1f}"]
        else:
            cells += ["", ""]
        columns = read_csv(path) if path.exists() else None
        for support in ("B1", "B2"):
            if columns is not None and f"transmitted_force_y_{support}_N" in columns:
                force, speed = support_peak(columns, support)
                cells += [f"{force:.1f}", f"{speed:.1f}"]
            else:
                cells += ["", ""]
        cells.append("yes" if case.get("complete", True) else "**no** (stopped early)")
        rows.append(tuple(cells))
    return Table(("case", "peak orbit [µm]", "at speed [rad/s]", "peak force at B1 [N]",
                  "at speed [rad/s]", "peak force at B2 [N]", "at speed [rad/s]", "complete"),
                 tuple(rows))


# --------------------------------------------------------------------------- files, stages, config


FILE_SUFFIXES = (".csv", ".json", ".vtu", ".msh", ".toml", ".md")


def file_links(out):
    """``(label, relative link)`` of the run's data files, stage by stage."""
    files = [p for p in sorted(out.glob("*/*")) + sorted(out.glob("*"))
             if p.is_file() and p.suffix in FILE_SUFFIXES and p.name != "report.md"]
    seen, links = set(), []
    for path in files:
        rel = Path(os.path.relpath(path, out)).as_posix()
        if rel not in seen:
            seen.add(rel)
            links.append((rel, rel))
    return tuple(links)


def _stage_blocks(records):
    rows = []
    for name, record in records.items():
        status = record["status"] + (" (reused)" if record.get("reused") else "")
        rows.append((name, status, f"{record.get('wall_time_s', float('nan')):.1f}"))
    blocks = [Heading("Stages", 2, "stages"), Table(("stage", "status", "wall time [s]"),
                                                   tuple(rows))]
    for name, record in records.items():
        if record["status"] != "done":
            blocks.append(Paragraph(f"**Stage {name} failed:** {record.get('error', '?')}. "
                                    "The stages before it kept their outputs; the stages after "
                                    "it did not run."))
    return blocks


def _config_blocks(study):
    rows = []
    for section, params in study.schema.items():
        canonical = study.canonical([section])[section]
        for name, param in params.items():
            key = param.key(name)
            mark = "**assumed**" if param.source == "assumed" else param.source
            changed = "" if study.is_default(section, name) else " (changed)"
            rows.append((f"`{section}.{key}`", _fmt(canonical[key]) + changed, mark))
    counts = {s: sum(1 for p in study.schema.values() for q in p.values() if q.source == s)
              for s in ("paper", "assumed", "choice")}
    return [Heading("Configuration", 2, "configuration"),
            Paragraph(f"{counts['paper']} values come from the paper, {counts['assumed']} are "
                      f"our assumptions (marked **assumed**, reasons under [Caveats](#assumed)) "
                      f"and {counts['choice']} are numerical settings. Config hash "
                      f"`{study.hash()}`; the full annotated file is `config.toml`."),
            Details(f"All {len(rows)} configuration values",
                    (Table(("key", "value", "source"), tuple(rows)),))]


# --------------------------------------------------------------------------- the report


def draw_report_figures(study, out):
    """Figures the report draws from the run's scenario: fig. 10, the rotor, and, with a
    saturating calibration, the run-up's currents on it (they are not inputs of the calibrate
    stage, so its folder cannot hold that figure)."""
    from mrcal.report.runup_figures import figure_rotor
    outputs = study.si("outputs")
    if not outputs["figures"]:
        return
    scenario = scenario_of_run(out, study)
    fig = figure_rotor(scenario["rotor"], scenario["damper"])
    save_figure(fig, out / REPORT_FOLDER / "fig10_rotor.png", dpi=int(outputs["dpi"]))
    fig = saturation_figure(scenario, out)
    if fig is not None:
        save_figure(fig, out / REPORT_FOLDER / "saturation_at_run_currents.png",
                    dpi=int(outputs["dpi"]))


def saturation_figure(scenario, out):
    """The run-up's currents on a saturating calibration of ``out/calibrate``, or None."""
    from dynamics.film.law import InductionLaw
    from mrcal.report.calibration_figures import figure_run_currents, run_currents
    path = out / "calibrate" / "calibration.json"
    if "tabulated_law" not in (read_json(path) or {}):
        return None
    return figure_run_currents(read_csv(out / "calibrate" / "induction.csv"),
                               InductionLaw.from_json(path), run_currents(scenario),
                               scenario["damper"]["clearance_m"])


def report_blocks(study, out, records, quick=False):
    """The report as a list of document blocks."""
    from mrcal.config.schema.dynamics import effective_study
    study = effective_study(study)      # the values the run used (config.toml shows the same)
    stamp = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")
    scenario = scenario_of_run(out, study)
    figures = paper_figures({role: case["label"] for role, case in scenario["cases"].items()})
    anchors = {f.anchor for f in figures if (out / f.file).exists()}
    blocks = [Heading("mrcal study report", 1),
              Paragraph(f"mrcal {__version__}, written {stamp}"
                        + (", **quick mode** (coarse mesh, short run-up)" if quick else "")
                        + f". Output folder `{out}`.")]
    blocks += _verdict_blocks(out)
    blocks += [Contents()]
    blocks += _finding_blocks(out, scenario, anchors)
    blocks += _caveat_blocks(out, study, scenario)
    blocks += _figure_blocks(out, figures, scenario)
    blocks += [Heading("Files of the run", 2, "files"),
               Paragraph("Relative links: they work while this page sits in its run folder."),
               Links(file_links(out))]
    blocks += _stage_blocks(records)
    blocks += _config_blocks(study)
    return blocks


def write_report(study, out, records, quick=False):
    """Write report.md and report.html into ``out``; returns the HTML path."""
    out = Path(out)
    draw_report_figures(study, out)
    blocks = report_blocks(study, out, records, quick)
    write_text(out / "report.md", to_markdown(blocks, out))
    return write_text(out / "report.html", to_html(blocks, "mrcal study report"))
