"""Magnetostatic FEM (scikit-fem, P2) of the damper cross-section and its post-processing.

The mesh, basis, forms and assembly are scikit-fem's (fem.mesh, fem.forms, fem.formulation);
scikit-fem objects stay inside this package: results are plain arrays (FieldSolution).
Materials are objects evaluated at the quadrature points: LinearMaterial (the paper's model)
and BHCurve (saturating, solved by Newton's method); BH_CURVES is the built-in library.
"""

from fem.axisymmetric import Axisymmetric
from fem.bh_curves import BH_CURVES, BHCurve, BHCurveError
from fem.formulation import Planar
from fem.inductance import CoilInductance, coil_inductance
from fem.induction import element_mean_induction, film_means, peak_induction
from fem.magnetostatic import (FieldSolution, MagnetostaticProblem, p2_dof_count, scaled_field,
                               solve_section)
from fem.materials import MU0, LinearMaterial, Materials, current_density
from fem.newton import NewtonConvergenceError, NewtonSettings, TangentFactors

__all__ = ["Axisymmetric", "BHCurve", "BHCurveError", "BH_CURVES", "CoilInductance",
           "FieldSolution", "LinearMaterial", "MU0", "MagnetostaticProblem", "Materials",
           "NewtonConvergenceError", "NewtonSettings", "Planar", "TangentFactors",
           "coil_inductance", "current_density", "element_mean_induction", "film_means",
           "p2_dof_count", "peak_induction", "scaled_field", "solve_section"]
