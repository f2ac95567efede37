"""The ``[outputs]`` section (how results are written) and ``[limits]`` (cost bounds).

Every size a user can set is bounded by an estimate of its cost before anything runs, so that a
typo (``mesh.resolution = 1e6``) is refused in milliseconds with the estimate, instead of
allocating gigabytes. A limit is raised on purpose with ``--set limits.<key>=N``.
"""

from mrcal.config.study import Param
from mrcal.errors import ConfigError

# The default mesh (mesh.size 1 mm, resolution 1, 4 film layers) has about this many P2
# triangles; the count grows with (resolution / size)^2 (geometry.mesher's tensor grid).
DEFAULT_ELEMENTS = 22_500
DEFAULT_SIZE_M = 1.0e-3
# What one P2 element costs in the sweep: about 0.4 kB of factorisation and 9 us of solve
# (benchmarks/bench_fem.py on the 2-core development machine: 145 ms at 22 496 triangles)
BYTES_PER_ELEMENT = 400.0
SECONDS_PER_ELEMENT = 9e-6
# One recorded sample of a run-up is about 40 columns of 8 bytes
BYTES_PER_SAMPLE = 320.0
# One P2 triangle of a field VTU (A, nodal B, the cell arrays, compressed): 2.38 MB for the
# default mesh's 22 500 triangles
BYTES_PER_FIELD_ELEMENT = 106.0

SECTIONS = {
    "outputs": {
        "figures": Param(True, None, "write PNG figures beside the data", source="choice"),
        "dpi": Param(130, None, "resolution of the PNG figures, dots per inch", source="choice",
                     check="positive"),
        "fields": Param("two", None, "field files (VTU) of the calibration for ParaView: 'two' "
                        "(concentric at 1 A, most eccentric at 2 A) or 'all' (every position at "
                        "every current, in calibrate/fields/ with their collection sweep.pvd; "
                        "about 2 MB each on the default mesh)", source="choice",
                        choices=("two", "all")),
    },
    "limits": {
        "max_elements": Param(2_000_000, None, "largest mesh (P2 triangles) a run may build: "
                              "about 0.8 GB and 20 s per position", source="choice",
                              check="positive"),
        "max_positions": Param(200, None, "most eccentric positions of a calibration sweep",
                               source="choice", check="positive"),
        "max_campbell_points": Param(100_000, None, "most speeds of a Campbell diagram",
                                     source="choice", check="positive"),
        "max_samples": Param(2_000_000, None, "most recorded samples of one run-up case "
                             "(end time / record interval)", source="choice", check="positive"),
        "max_dpi": Param(1200, None, "highest figure resolution, dots per inch",
                         source="choice", check="positive"),
        "max_field_files": Param(400, None, "most field files (VTU) of outputs.fields = 'all' "
                                 "(positions x currents): about 1 GB on the default mesh",
                                 source="choice", check="positive"),
    },
}

# smallest coil current of a calibration: below it B is within round-off of zero and I/B
# (the linear fit) loses every digit
MIN_SWEEP_CURRENT_A = 1e-6


def estimated_elements(mesh):
    """P2 triangles of a mesh with the [mesh] values ``mesh`` (SI), largest resolution used."""
    resolution = max(mesh["resolution"], mesh["quick_resolution"])
    layers = max(mesh["film_layers"] / 4.0, 1.0)
    return DEFAULT_ELEMENTS * (resolution * DEFAULT_SIZE_M / mesh["size"]) ** 2 * layers


def _over(study, key, value, limit, what):
    name = study.key("limits", key)
    raise ConfigError(f"{what}: estimated {value:.3g}, above {name} = {limit:g}; raise it "
                      f"with --set {name}=N if you mean it")


def validate(study):
    """Refuse sizes whose estimated cost exceeds [limits] (ConfigError with the estimate).

    It runs before the other areas' checks, which build objects of these sizes."""
    limits = study.si("limits")
    elements = estimated_elements(study.si("mesh"))
    if elements > limits["max_elements"]:
        keys = ", ".join(study.key("mesh", k) for k in ("resolution", "quick_resolution",
                                                         "size", "film_layers"))
        _over(study, "max_elements", elements, limits["max_elements"],
              f"{keys}: P2 triangles (about {elements * BYTES_PER_ELEMENT / 1e9:.3g} GB, "
              f"{elements * SECONDS_PER_ELEMENT:.3g} s per position)")
    sweep = study.si("sweep")
    for key in ("positions", "quick_positions"):
        if sweep[key] > limits["max_positions"]:
            _over(study, "max_positions", sweep[key], limits["max_positions"],
                  f"{study.key('sweep', key)}: the FEM solves")
    if min(sweep["currents"]) < MIN_SWEEP_CURRENT_A:
        raise ConfigError(f"{study.key('sweep', 'currents')}: each current must be at least "
                          f"{MIN_SWEEP_CURRENT_A:g} A (below it the film induction is lost in "
                          f"round-off), got {min(sweep['currents']):g} A")
    points = study.si("speed")["campbell_points"]
    if points > limits["max_campbell_points"]:
        _over(study, "max_campbell_points", points, limits["max_campbell_points"],
              f"{study.key('speed', 'campbell_points')}: Campbell speeds")
    speed, integrator = study.si("speed"), study.si("integrator")
    samples = speed["end_time"] / integrator["record_interval"]
    if samples > limits["max_samples"]:
        _over(study, "max_samples", samples, limits["max_samples"],
              f"{study.key('integrator', 'record_interval')}: samples per case (about "
              f"{samples * BYTES_PER_SAMPLE / 1e9:.3g} GB)")
    dpi = study.si("outputs")["dpi"]
    if dpi > limits["max_dpi"]:
        _over(study, "max_dpi", dpi, limits["max_dpi"], f"{study.key('outputs', 'dpi')}: dpi")
    if study.si("outputs")["fields"] == "all":
        files = field_files(study)
        if files > limits["max_field_files"]:
            size = files * elements * BYTES_PER_FIELD_ELEMENT
            _over(study, "max_field_files", files, limits["max_field_files"],
                  f"{study.key('outputs', 'fields')} = 'all': field files (positions x "
                  f"currents, about {size / 1e9:.3g} GB)")


def field_files(study):
    """Field files of ``outputs.fields = "all"``: every position of the larger sweep at every
    current solved (the low currents too with saturating materials)."""
    sweep = study.si("sweep")
    currents = set(sweep["currents"])
    if study.si("materials")["model"] != "linear":
        currents |= set(sweep["low_currents"])
    return max(sweep["positions"], sweep["quick_positions"]) * len(currents)
