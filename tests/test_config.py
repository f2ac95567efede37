"""The configuration machinery: units in key names, layering, type and sign checks."""

import dataclasses

import pytest

from mrcal.config.study import Param, Study, parse_override
from mrcal.errors import ConfigError

SCHEMA = {
    "geometry": {
        "clearance": Param(2.5, "mm", "film", source="paper", check="positive"),
        "eccentricity": Param(0.0, "mm", "offset", check="nonnegative"),
        "mu_r_film": Param(5.0, None, "relative permeability", source="paper", check="positive"),
        "turns": Param(240, None, "turns per coil", source="paper", check="positive"),
    },
    "sweep": {
        "currents": Param([0.5, 1.0], "A", "currents", source="choice", check="positive"),
        "model": Param("bingham", None, "fluid model", choices=("bingham", "bilinear")),
        "figures": Param(True, None, "draw figures", source="choice"),
    },
}


class _Error(ValueError):
    def __init__(self, field, message):
        self.field = field
        super().__init__(f"{field}: {message}")


@dataclasses.dataclass(frozen=True)
class Gap:
    clearance: float
    eccentricity: float

    def __post_init__(self):
        if self.eccentricity >= self.clearance:
            raise _Error("eccentricity", "must be smaller than the clearance")


def study(**table):
    return Study.defaults(SCHEMA).updated(table)


def test_defaults_are_si():
    si = Study.defaults(SCHEMA).si("geometry")
    assert si["clearance"] == pytest.approx(2.5e-3, rel=1e-15)
    assert Study.defaults(SCHEMA).si("sweep")["currents"] == (0.5, 1.0)


def test_any_unit_of_the_right_dimension_is_converted():
    assert study(geometry={"clearance_um": 2000}).si("geometry")["clearance"] == pytest.approx(2e-3)
    assert study(geometry={"clearance_m": 0.001}).si("geometry")["clearance"] == 0.001
    assert study(sweep={"currents_mA": [500, 2000]}).si("sweep")["currents"] == pytest.approx((0.5, 2.0))


@pytest.mark.parametrize(
    "table, words",
    [
        ({"geometry": {"clearence_mm": 1.0}}, ["geometry.clearence_mm", "unknown key", "clearance_mm"]),
        ({"geometry": {"clearance": 1.0}}, ["geometry.clearance", "missing unit", "clearance_mm"]),
        ({"geometry": {"clearance_A": 1.0}}, ["geometry.clearance_A", "wrong unit", "length"]),
        ({"geometry": {"clearance_furlong": 1.0}}, ["unknown unit", "furlong"]),
        ({"geometry": {"clearance_mm": -1.0}}, ["geometry.clearance_mm", "positive"]),
        ({"geometry": {"clearance_mm": "wide"}}, ["geometry.clearance_mm", "expected a number"]),
        ({"geometry": {"clearance_mm": True}}, ["expected a number"]),
        ({"geometry": {"clearance_mm": float("nan")}}, ["finite"]),
        ({"geometry": {"turns": 2.5}}, ["geometry.turns", "integer"]),
        ({"geometry": {"mu_r_film_mm": 5}}, ["dimensionless"]),
        ({"geometry": {"clearance_mm": 1.0, "clearance_um": 900}}, ["already given"]),
        ({"sweep": {"currents_A": [1.0, -2.0]}}, ["sweep.currents_A", "positive"]),
        ({"sweep": {"currents_A": []}}, ["non-empty list"]),
        ({"sweep": {"model": "maxwell"}}, ["sweep.model", "bingham"]),
        ({"sweep": {"figures": "yes"}}, ["true or false"]),
        ({"geometri": {}}, ["geometri", "unknown section", "geometry"]),
    ],
)
def test_bad_values_name_the_key_and_the_problem(table, words):
    with pytest.raises(ConfigError) as caught:
        study(**table)
    message = str(caught.value)
    assert "\n" not in message
    for word in words:
        assert word in message


def test_build_maps_dataclass_errors_to_keys():
    ok = study(geometry={"eccentricity_mm": 1.0}).build("geometry", Gap)
    assert ok == Gap(clearance=2.5e-3, eccentricity=1.0e-3)
    with pytest.raises(ConfigError, match=r"^geometry\.eccentricity_mm: must be smaller"):
        study(geometry={"eccentricity_mm": 3.0}).build("geometry", Gap)


def test_layering_defaults_file_then_set(tmp_path):
    path = tmp_path / "study.toml"
    path.write_text("[geometry]\nclearance_mm = 2.0\neccentricity_mm = 0.5\n")
    resolved = Study.resolve(path, ["geometry.clearance_um=1800"], schema=SCHEMA)
    si = resolved.si("geometry")
    assert si["clearance"] == pytest.approx(1.8e-3)  # --set beats the file
    assert si["eccentricity"] == pytest.approx(0.5e-3)  # the file beats the default
    assert si["mu_r_film"] == 5.0  # untouched default


def test_missing_and_malformed_files(tmp_path):
    with pytest.raises(ConfigError, match="file not found"):
        Study.resolve(tmp_path / "absent.toml", schema=SCHEMA)
    bad = tmp_path / "bad.toml"
    bad.write_text("[geometry\nclearance_mm = \n")
    with pytest.raises(ConfigError, match="malformed TOML"):
        Study.resolve(bad, schema=SCHEMA)


def test_override_parsing():
    assert parse_override("sweep.model=bilinear") == {"sweep": {"model": "bilinear"}}
    assert parse_override("sweep.currents_A=[1, 2]") == {"sweep": {"currents_A": [1, 2]}}
    with pytest.raises(ConfigError, match="section.key=value"):
        parse_override("clearance=1")


def test_toml_round_trip_keeps_values_and_hash(tmp_path):
    changed = study(geometry={"clearance_um": 1234.5}, sweep={"model": "bilinear"})
    path = tmp_path / "resolved.toml"
    path.write_text(changed.to_toml())
    again = Study.resolve(path, schema=SCHEMA)
    assert again.hash() == changed.hash()
    assert again.si("geometry")["clearance"] == pytest.approx(1.2345e-3, rel=1e-12)


def test_hash_depends_only_on_the_named_sections():
    base = Study.defaults(SCHEMA)
    other = base.updated({"sweep": {"model": "bilinear"}})
    assert other.hash("geometry") == base.hash("geometry")
    assert other.hash("sweep") != base.hash("sweep")


def test_annotated_toml_marks_sources():
    text = Study.defaults(SCHEMA).to_toml()
    assert "clearance_mm = 2.5" in text
    assert "(paper)" in text and "(assumed)" in text and "[mm]" in text


def test_every_unit_dimension_has_a_sanity_bound():
    """A unit token added without its dimension's sanity magnitude would make every
    configuration that uses it fail with a KeyError (the merge of the coil keys did)."""
    from mrcal.config import units

    dimensions = {dimension for dimension, _, _ in units.UNITS.values()}
    assert dimensions <= set(units.SANE_MAGNITUDE)
