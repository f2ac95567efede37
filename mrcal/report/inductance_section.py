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
            f"({coil['turns']} turns; coil.inductance_model = \"calibration\" uses it)."))
    return blocks
