"""The calibration sweep with saturating materials: every current solved, chains in parallel."""

import pickle

import numpy as np

from fem import Materials
from fem.bh_curves import BH_CURVES, BHCurveError
from fem.newton import NewtonConvergenceError
from geometry import MeshSpacing, section_example
from mrcal.calibration.sweep import (FilmSweep, balanced_chains, default_workers, induction_table,
                                     run_sweep)

SATURATING = Materials(steel=BH_CURVES["aisi_1010"], mr_fluid=BH_CURVES["lord_mrf_132dg"])
SWEEP = FilmSweep(0.25e-3, 4.75e-3, 4, (1.0, 2.0), 2.5e-3, 2.0)
COARSE = MeshSpacing(resolution=0.3)


def test_parallel_chains_give_the_serial_sweep_to_newton_tolerance():
    # two processes, each a chain of positions (the second starts from A = 0), against one
    # chain warm-started throughout: the same table to 1e-8 (Newton's default tolerance leaves
    # ~1e-10 in the film induction), and every row from its own nonlinear solve
    serial = run_sweep(section_example(), SATURATING, COARSE, SWEEP, workers=1)
    parallel = run_sweep(section_example(), SATURATING, COARSE, SWEEP, workers=2)
    a, b = induction_table(serial, SWEEP), induction_table(parallel, SWEEP)
    assert np.array_equal(a["film_thickness_m"], b["film_thickness_m"])
    assert np.allclose(a["B_mean_abs_T"], b["B_mean_abs_T"], rtol=1e-8, atol=0)
    assert all(f.iterations > 0 for r in parallel for f in r.fields.values())
    assert parallel[0].problem is None and parallel[0].field(1.5).current == 1.5  # rebuilt
    ratio = b["B_mean_abs_T"][b["current_A"] == 2.0] / b["B_mean_abs_T"][b["current_A"] == 1.0]
    assert np.all(ratio < 1.9)  # saturation: not the linear scaling


def test_kept_factorisations_give_the_exactly_factorised_sweep():
    # every Newton step factorised (max_cg = 0) against the default, where kept
    # factorisations precondition CG: the same table to Newton's tolerance (1e-8, as above)
    exact = run_sweep(section_example(), SATURATING, COARSE, SWEEP, workers=1, max_cg=0)
    kept = run_sweep(section_example(), SATURATING, COARSE, SWEEP, workers=1)
    a, b = induction_table(exact, SWEEP), induction_table(kept, SWEEP)
    assert np.allclose(a["B_mean_abs_T"], b["B_mean_abs_T"], rtol=1e-8, atol=0)


def test_linear_materials_stay_in_one_process():
    assert default_workers(Materials()) == 1 and default_workers(SATURATING) >= 1


def test_solver_errors_cross_process_boundaries_intact():
    error = pickle.loads(pickle.dumps(NewtonConvergenceError(2.0, "eccentricity 1 mm",
                                                             [1.0, 0.5], "stalled")))
    assert error.current == 2.0 and error.position == "eccentricity 1 mm"
    assert error.residual == 0.5 and "stalled" in str(error)
    curve_error = pickle.loads(pickle.dumps(BHCurveError("steel", 3, "not monotone")))
    assert curve_error.index == 3 and str(curve_error) == "steel: point 3: not monotone"


def test_chains_are_contiguous_and_the_eccentric_one_is_shorter():
    # weights 1 + e / e_max: the default 10 positions split 6 + 4 (cost shares 0.51 / 0.49),
    # every position in exactly one chain, in order
    e = np.linspace(0.0, 2.25e-3, 10)
    chains = balanced_chains(e, 2)
    assert [c.size for c in chains] == [6, 4]
    assert np.array_equal(np.concatenate(chains), e)
    assert [c.size for c in balanced_chains(e[:4], 2)] == [2, 2]


def test_the_parallel_sweep_bar_moves_at_every_solved_position(monkeypatch):
    # the bar counts positions solved in the worker processes (it sat at 0 of 2 chains until
    # the end before); linear materials keep it fast, the path is that of saturating ones
    from mrcal.calibration import sweep as sweep_module

    class Recorder:
        def __init__(self, total, **kwargs):
            self.total, self.n, self.closed = total, 0, False
            recorded.append(self)

        def update(self, n=1):
            self.n += n

        def close(self):
            self.closed = True

    recorded = []
    monkeypatch.setattr(sweep_module, "bar", Recorder)
    results = run_sweep(section_example(), Materials(), COARSE, SWEEP, workers=2)
    [shown] = recorded
    assert shown.total == len(results) == len(SWEEP.eccentricities())
    assert shown.n == shown.total and shown.closed
