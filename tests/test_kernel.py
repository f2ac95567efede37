"""The compiled kernel (dynamics/film/kernel.py) against the generic paths that share none of its
per-state loops: the damper's generic path (the rheology's array methods over all nodes at once,
taken by any rheology class other than the built-in ones) and the rotor's generic right-hand side
(the dampers' ``force`` and the numpy equations of dynamics/rotor/rigid.py)."""

import dataclasses

import numpy as np
import pytest

from dynamics import (FilmContactError, InductionLaw, LinearDamper, damper_example,
                      rotor_example)
from dynamics.film.law import TabulatedLaw
from dynamics.film.rheology import BilinearBingham, Bingham, compiled_nu
from dynamics.film.yield_stress import mrf_132dg
from dynamics.rotor.profiles import ConstantCurrent, SineRamp
from dynamics.rotor.runup import RunUp, jacobian, rhs


class GenericBilinear(BilinearBingham):
    """The bilinear film through its array methods: it declines the compiled form."""

    def compiled(self):
        return None


class GenericBingham(Bingham):
    """The Bingham film through its array methods."""

    def compiled(self):
        return None


class ChangedBingham(Bingham):
    """A subclass that changes a method the kernel replaces: no compiled form, by itself."""

    def film_load(self, *args):
        return 2 * super().film_load(*args)


@dataclasses.dataclass(frozen=True)
class Delegate:
    """A law (``B``) or yield stress (``tau_y``) without a compiled form: the generic path."""

    law: object

    def B(self, h, current):
        return self.law.B(h, current)

    def tau_y(self, b):
        return self.law.tau_y(b)

    def summary(self):
        return self.law.summary()


@dataclasses.dataclass(frozen=True)
class Wrapped:
    """A damper the rotor kernel does not know: the generic right-hand side."""

    damper: object

    def force(self, *args):
        return self.damper.force(*args)

    @property
    def clearance(self):
        return self.damper.clearance


def states(n, clearance, seed=5):
    rng = np.random.default_rng(seed)
    e = np.concatenate([rng.uniform(0, 0.9, n), rng.uniform(0.9, 0.999, n)]) * clearance
    angle, heading = rng.uniform(0, 2 * np.pi, 2 * n), rng.uniform(0, 2 * np.pi, 2 * n)
    speed = 10 ** rng.uniform(-3, 0, 2 * n)
    return (e * np.cos(angle), e * np.sin(angle), speed * np.cos(heading),
            speed * np.sin(heading), rng.uniform(0, 2, 2 * n))


def test_only_the_builtin_rheologies_are_compiled():
    assert compiled_nu(Bingham()) == 0.0 and compiled_nu(BilinearBingham(100.0)) == 0.01
    assert compiled_nu(GenericBilinear()) is None
    assert compiled_nu(ChangedBingham()) is None        # the kernel would ignore the change
    assert compiled_nu(object()) is None                 # no compiled() at all


def saturating_table(currents, films=np.linspace(0.25e-3, 4.75e-3, 19)):
    """A TabulatedLaw of an analytic saturating circuit, I / B = X1 (1 + (I / I_k)^2)^(1/2) +
    X2 h (tests/test_nonlinear_calibration.py), at the given swept currents (A)."""
    x1, x2, b_sat = 0.33, 500.0, 0.5
    b = currents[:, None] / (x1 * np.sqrt(1 + (currents[:, None] / (b_sat * x1)) ** 2)
                             + x2 * films[None, :])
    return TabulatedLaw(films, currents, b, 1.0 / (x1 + x2 * films))


def test_the_tabulated_laws_run_in_the_kernel_as_on_the_generic_path():
    law = saturating_table(np.array([0.01, 0.03, 0.1, 0.25, 0.5, 1.0, 1.5, 2.0]))
    for rheology in (Bingham(), BilinearBingham(1e3)):
        d = dataclasses.replace(damper_example(law=law), rheology=rheology,
                                yield_stress=mrf_132dg())
        assert d.generic_path is None and d._kernel_arguments() is not None
        g = dataclasses.replace(d, law=Delegate(law), yield_stress=Delegate(d.yield_stress))
        assert "induction law Delegate" in g.generic_path
        assert "yield-stress law Delegate" in g.generic_path
        s = states(200, d.clearance)
        # every current band: zero, below the first swept current, inside, beyond the largest
        s = s[:4] + (np.resize([0.0, 0.004, 0.04, 0.7, 2.6], s[4].size),)
        got, ref = np.array(d.force(*s)), np.array(g.force(*s))
        # the same interpolants, evaluated per node in the kernel and by numpy over arrays:
        # rounding only, amplified near contact as for the paper law (measured 4e-13)
        scale = np.maximum(np.hypot(*ref), 1e-12)
        assert np.max(np.hypot(*(got - ref)) / scale) < 1e-9
        assert np.any(np.hypot(*ref) > 1.0)     # the films carry load: the check is not void


@pytest.mark.parametrize("rheology, generic", [(Bingham(), GenericBingham()),
                                               (BilinearBingham(1e3), GenericBilinear(1e3)),
                                               (BilinearBingham(1e2), GenericBilinear(1e2))])
def test_compiled_force_equals_the_generic_path(rheology, generic):
    d = dataclasses.replace(damper_example(), rheology=rheology)
    assert d._kernel_arguments() is not None
    g = dataclasses.replace(d, rheology=generic)
    assert g._kernel_arguments() is None
    s = states(200, d.clearance)
    got, ref = np.array(d.force(*s)), np.array(g.force(*s))
    # the same rule evaluated in another order (per node vs numpy sums): rounding only, which
    # the near-contact 1/h^3 load amplifies to ~1e-11 at most (measured 1e-12 ... 1e-10)
    assert np.max(np.hypot(*(got - ref)) / np.hypot(*ref)) < 1e-9
    one = tuple(float(x[3]) for x in s)
    assert d.force(*one) == pytest.approx(g.force(*one), rel=1e-9)


def test_compiled_force_raises_like_the_generic_path():
    d = damper_example()
    with pytest.raises(FilmContactError):
        d.force(d.clearance, 0.0, 0.0, 0.0, 1.0)
    with pytest.raises(FilmContactError):
        d.force(np.array([0.0, d.clearance]), 0.0, 0.0, 0.0, 1.0)
    with pytest.raises(Exception, match="vy"):
        d.force(0.0, 0.0, np.nan, 0.0, 1.0)


def systems(damper):
    speed = SineRamp(100.0, 400.0, 0.1, 1.0)
    return (RunUp(rotor_example(), (damper, damper), speed, ConstantCurrent(1.5)),
            RunUp(rotor_example(), (Wrapped(damper), Wrapped(damper)), speed,
                  ConstantCurrent(1.5)))


@pytest.mark.parametrize("damper", [damper_example(), LinearDamper(300.0, 1e5)])
def test_compiled_rhs_and_jacobian_equal_the_generic_ones(damper):
    compiled, generic = systems(damper)
    assert compiled._compiled is not None and generic._compiled is None
    # 0.1-0.2 mm and mrad off centre, whirling at a few cm/s and rad/s
    x = np.array([1.5e-4, -1.0e-4, 2.0e-4, 1.2e-4, 0.03, 0.02, -0.04, 0.05])
    for t in (0.05, 0.6):
        # same formulas, another order of the sums: rounding only
        np.testing.assert_allclose(rhs(compiled, t, x), rhs(generic, t, x), rtol=1e-12,
                                   atol=1e-12 * np.abs(rhs(generic, t, x)).max())
        many = np.column_stack([x, 0.5 * x])
        np.testing.assert_allclose(rhs(compiled, t, many), rhs(generic, t, many), rtol=1e-12,
                                   atol=1e-12 * np.abs(rhs(generic, t, many)).max())
        # forward differences with the same steps: the rounding of the rhs over the step
        # (1e-7 relative) leaves ~1e-8 of each entry's scale
        jc, jg = jacobian(compiled, t, x), jacobian(generic, t, x)
        np.testing.assert_allclose(jc, jg, rtol=1e-6, atol=1e-8 * np.abs(jg).max())


def test_compiled_rhs_raises_film_contact():
    compiled, _ = systems(damper_example())
    x = np.zeros(8)
    x[0] = compiled.dampers[0].clearance
    with pytest.raises(FilmContactError):
        rhs(compiled, 0.0, x)


def test_a_run_on_the_generic_path_says_so_in_one_log_line_naming_the_object(caplog):
    import logging

    import mrcal
    from mrcal.stages.simulate import simulate
    study = mrcal.Study.default().with_values({"current.cases": "low", "speed.end_time_s": 0.02})
    law = Delegate(InductionLaw.paper())
    with caplog.at_level(logging.INFO, logger="mrcal"):
        simulate(study, law)
    lines = [r.getMessage() for r in caplog.records if "generic" in r.getMessage()]
    assert len(lines) == 1 and "induction law Delegate" in lines[0]
    caplog.clear()
    with caplog.at_level(logging.INFO, logger="mrcal"):
        simulate(study)                                  # the paper law compiles: silent
    assert not [r for r in caplog.records if "generic" in r.getMessage()]
