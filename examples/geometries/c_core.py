"""A C-core with an air gap, drawn with the gmsh Python API (lengths in mm).

A square steel core (side ``side_mm``, legs ``leg_mm`` wide) has a horizontal gap of
``gap_mm`` in its right leg; a coil of ``TURNS`` turns is wound on the left leg (its two
cross-sections, +J in the window, -J outside). Its magnetic circuit, B = mu0 N I / (g + l / mu_r),
is the check of tests/test_drawing.py. mrcal calls ``draw(gmsh, parameters)`` with the
``PARAMETERS`` below updated by the configuration.
"""

PARAMETERS = {"gap_mm": 1.0, "side_mm": 60.0, "leg_mm": 10.0, "coil_mm": 5.0, "box_mm": 200.0}
TURNS = 100


def draw(gmsh, p):
    occ = gmsh.model.occ
    s, w, g, t, b = p["side_mm"], p["leg_mm"], p["gap_mm"], p["coil_mm"], p["box_mm"]
    core = occ.addRectangle(-s / 2, -s / 2, 0, s, s)
    window = occ.addRectangle(-s / 2 + w, -s / 2 + w, 0, s - 2 * w, s - 2 * w)
    gap = occ.addRectangle(s / 2 - w, -g / 2, 0, w, g)
    steel, _ = occ.cut([(2, core)], [(2, window), (2, gap)], removeTool=False)
    occ.remove([(2, window)])
    height = s - 2 * w - 2 * t
    coil_in = occ.addRectangle(-s / 2 + w, -height / 2, 0, t, height)
    coil_out = occ.addRectangle(-s / 2 - t, -height / 2, 0, t, height)
    box = occ.addRectangle(-b / 2, -b / 2, 0, b, b)
    parts = steel + [(2, gap), (2, coil_in), (2, coil_out)]
    air, _ = occ.cut([(2, box)], parts, removeTool=False)
    occ.fragment(parts + air, [])
    occ.synchronize()
    groups = {"core": steel, "gap": [(2, gap)], "coil_in": [(2, coil_in)],
              "coil_out": [(2, coil_out)], "air": air}
    for name, entities in groups.items():
        gmsh.model.addPhysicalGroup(2, [tag for _, tag in entities], name=name)
