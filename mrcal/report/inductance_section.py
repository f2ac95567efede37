"""The report's calibration blocks of issue 20: the coil's inductance (calibration.json's
``inductance`` and ``coil_flux``) and the axisymmetric concentric fit beside the planar one
(``axisymmetric``). Reads only the calibration's record, never the library."""

from mrcal.report.document import Paragraph, Table


def _inductance_table(block):
    """Psi/I and dPsi/dI at the first and the last position, per current."""
    unit = block["units"]["apparent_H"]
    first, last = 0, len(block["positions_m"]) - 1
    where = {first: "first", last: "last"}
    header = ["current [A]"]
    for k in sorted(where):
        position = f"{block['position'].removesuffix('_m')} {block['positions_m'][k] * 1e3:.2f} mm"
        header += [f"Ψ/I at {position} [{unit}]", f"dΨ/dI at {position} [{unit}]"]
    rows = []
    for j, current in enumerate(block["current_A"]):
        cells = [f"{current:g}"]
        for k in sorted(where):
            cells += [f"{block['apparent_H'][k][j]:.4g}", f"{block['differential_H'][k][j]:.4g}"]
        rows.append(tuple(cells))
    return Table(tuple(header), tuple(rows))


def _planar_estimate(coil):
    estimate = coil.get("planar_estimate")
    if not estimate:
        return ""
    ratio = estimate["apparent_H"][0] / coil["apparent_H"][0] - 1.0
    return (f"; the planar estimate ({estimate['source']}) would give "
            f"{estimate['apparent_H'][0]:.3g} H, {100 * ratio:+.0f} %")


def inductance_blocks(calibration):
    """The coil's inductance in the calibration summary; [] for an older calibration.json."""
    block = calibration.get("inductance")
    if not block:
        return []
    blocks = [Paragraph(
        f"Coil inductance from the field ({block['formulation']} model, {block['meaning']}; "
        f"docs/theory.md §11.3, §14): the apparent Ψ/I and the differential dΨ/dI at each "
        "current, at the concentric and at the extreme position (inductance.csv: every "
        "position)."), _inductance_table(block)]
    coil = calibration.get("coil_flux")
    if coil:
        blocks.append(Paragraph(
            f"The whole coil for the R–L drive ({coil['source']}): L = "
            f"{coil['apparent_H'][0]:.3g} H at {coil['current_A'][1]:g} A, "
            f"{coil['apparent_H'][-1]:.3g} H at {coil['current_A'][-1]:g} A "
            f"({coil['turns']} turns; coil.inductance_model = \"calibration\" uses it)"
            + _planar_estimate(coil) + "."))
    return blocks


def _law_row(label, law, clearance, current):
    x1, x2 = law["X1_A_per_T"], law["X2_A_per_T_m"]
    return (label, f"{x1:.4f}", f"{x2 * 1e-3:.4f}", f"{current / (x1 + x2 * clearance):.4f}")


def axisymmetric_blocks(calibration):
    """The planar and axisymmetric X1, X2 side by side, with the difference stated; [] unless
    fem.formulation = "axisymmetric" (calibration.json's ``axisymmetric``)."""
    block = calibration.get("axisymmetric")
    if not block:
        return []
    versus = block["axisymmetric_vs_planar_concentric"]
    eccentric = block["axisymmetric_vs_planar_eccentric"]
    c, current = versus["clearance_m"], versus["current_A"]
    rows = tuple(_law_row(label, block[key], c, current) for label, key in (
        ("planar, eccentric sweep (the run-up's law)", "planar_eccentric"),
        ("planar, concentric sweep over the clearance", "planar_concentric"),
        ("axisymmetric, concentric sweep over the clearance", "axisymmetric_concentric")))
    h = block["clearances_m"]
    return [
        Paragraph(f"Planar cut against the annular coils (fem.formulation = \"axisymmetric\", "
                  f"docs/theory.md §14): {block['sweep']}, h from {h[0] * 1e3:g} to "
                  f"{h[-1] * 1e3:g} mm."),
        Table(("model", "X1 [A/T]", "X2 [A/(T mm)]",
               f"B at h = {c * 1e3:g} mm, {current:g} A [T]"), rows),
        Paragraph(f"The axisymmetric law differs from the planar concentric one by "
                  f"{100 * versus['X1_relative']:+.1f} % in X1 and "
                  f"{100 * versus['X2_relative']:+.2f} % in X2: the film's B at the nominal "
                  f"film is {100 * versus['B_relative_at_clearance']:+.1f} % "
                  f"({100 * eccentric['B_relative_at_clearance']:+.1f} % against the planar "
                  "eccentric law). X2, the film's own reluctance, agrees; the difference is in "
                  "X1, the steel and leakage part of the circuit, which the planar cut draws "
                  "as straight bars where the ring's radial legs widen with r.")]
