"""Planar magnetostatic FEM (scikit-fem, P2) of the damper cross-section and its post-processing."""

from fem.induction import element_mean_induction, film_means, flux_density
from fem.magnetostatic import FieldSolution, assemble, p2_basis, solve_insulated, solve_section
from fem.materials import MU0, Materials, current_density, reluctivity

__all__ = ["FieldSolution", "MU0", "Materials", "assemble", "current_density",
           "element_mean_induction", "film_means", "flux_density", "p2_basis", "reluctivity",
           "solve_insulated", "solve_section"]
