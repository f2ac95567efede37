"""Least-squares fit of the induction law B = I / (X1 + X2 h) (paper eq. 19), two ways.

* linear: I/B = X1 + X2 h, ordinary least squares on the reluctance-like quantity I/B;
* nonlinear: B itself, Gauss-Newton (scipy least_squares) started from the linear fit.
Both report residuals, R^2 and 95 % confidence intervals from the t distribution with n - 2
degrees of freedom and the covariance s^2 (J^T J)^-1 (exact for the linear fit, linearised for
the nonlinear one). FEM points carry no random noise: on them the intervals measure how well
the two-constant law describes the computed B(h), not a measurement uncertainty.
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class LawFit:
    """Fitted constants of B = I / (X1 + X2 h).

    Attributes
    ----------
    X1 : float
        A/T.
    X2 : float
        A/(T m).
    ci95 : tuple of float
        Half-widths of the 95 % confidence intervals of X1 (A/T) and X2 (A/(T m)).
    residuals : ndarray
        Data minus model: A/T for the linear fit (of I/B), T for the nonlinear fit (of B).
    r2 : float
        Coefficient of determination of the fitted quantity.
    method : str
        "linear I/B" or "nonlinear B".
    """

    X1: float
    X2: float
    ci95: tuple
    residuals: np.ndarray
    r2: float
    method: str

    def induction(self, film_thickness, current):
        """B in T of the fitted law at film thickness (m) and current (A)."""
        return np.asarray(current) / (self.X1 + self.X2 * np.asarray(film_thickness))

    def as_dict(self):
        """JSON-ready summary with units in the key names; intervals as [low, high]."""
        return {"method": self.method, "X1_A_per_T": self.X1, "X2_A_per_T_m": self.X2,
                "X1_ci95_A_per_T": [self.X1 - self.ci95[0], self.X1 + self.ci95[0]],
                "X2_ci95_A_per_T_m": [self.X2 - self.ci95[1], self.X2 + self.ci95[1]],
                "R2": self.r2, "rms_residual": float(np.sqrt(np.mean(self.residuals ** 2))),
                "max_abs_residual": float(np.max(np.abs(self.residuals))),
                "residual_unit": "A/T" if self.method.startswith("linear") else "T",
                "n_points": int(self.residuals.size)}


def _statistics(jacobian, residuals, data):
    """95 % half-widths of the parameters and R^2 of a least-squares fit."""
    dof = max(residuals.size - 2, 1)
    s2 = residuals @ residuals / dof
    cov = s2 * np.linalg.inv(jacobian.T @ jacobian)
    from scipy.stats import t as student_t  # imported here: 0.3 s that no other command needs

    half = student_t.ppf(0.975, dof) * np.sqrt(np.diag(cov))
    total = np.sum((data - data.mean()) ** 2)
    r2 = 1.0 - (residuals @ residuals) / total if total > 0 else 1.0
    return (float(half[0]), float(half[1])), float(r2)


class FitError(ValueError):
    """Data that the law B = I / (X1 + X2 h) cannot be fitted to."""


def _check(film_thickness, current, induction):
    h, i, b = (np.asarray(v, dtype=float) for v in (film_thickness, current, induction))
    if not (h.shape == i.shape == b.shape) or h.size < 3:
        raise FitError("film thickness, current and induction must be equal-length arrays of "
                         "at least 3 points")
    if np.any(b <= 0) or not np.all(np.isfinite(b)):
        raise FitError("the induction must be positive and finite to fit I / B")
    return h, i, b


def fit_linear(film_thickness, current, induction):
    """Fit I/B = X1 + X2 h by ordinary least squares.

    Parameters
    ----------
    film_thickness : array, m
    current : array, A
    induction : array, T (positive)

    Returns
    -------
    LawFit
    """
    h, i, b = _check(film_thickness, current, induction)
    y = i / b
    design = np.column_stack((np.ones_like(h), h))
    (x1, x2), *_ = np.linalg.lstsq(design, y, rcond=None)
    residuals = y - design @ (x1, x2)
    ci, r2 = _statistics(design, residuals, y)
    return LawFit(float(x1), float(x2), ci, residuals, r2, "linear I/B")


def fit_nonlinear(film_thickness, current, induction, start=None):
    """Fit B = I / (X1 + X2 h) to B itself (least squares in T).

    ``start`` is a LawFit to start from (default: the linear fit). X2 is scaled to A/(T mm)
    internally so both unknowns are of order one.
    """
    h, i, b = _check(film_thickness, current, induction)
    start = start or fit_linear(h, i, b)
    h_mm = h * 1e3

    def residual(p):
        return i / (p[0] + p[1] * h_mm) - b

    from scipy.optimize import least_squares

    solution = least_squares(residual, (start.X1, start.X2 * 1e-3), method="lm",
                             xtol=1e-15, ftol=1e-15, gtol=1e-15)
    x1, x2_mm = solution.x
    residuals = -solution.fun
    jacobian = solution.jac * np.array([1.0, 1e-3])  # residual = model - B: d(model)/d(X1, X2 [per m])
    ci, r2 = _statistics(jacobian, residuals, b)
    return LawFit(float(x1), float(x2_mm * 1e3), ci, residuals, r2, "nonlinear B")


def fit_table(table, rows=None):
    """Both fits of the mean |B| of an induction table.

    Parameters
    ----------
    table : dict of str to ndarray, shape (n,)
        The sweep's induction table, with ``film_thickness_m`` (m), ``current_A`` (A) and
        ``B_mean_abs_T`` (T).
    rows : ndarray of bool, shape (n,), optional
        The rows to fit (default all).

    Returns
    -------
    dict
        ``{"linear": LawFit, "nonlinear": LawFit}``: :func:`fit_linear`, and
        :func:`fit_nonlinear` started from it.
    """
    h, i, b = table["film_thickness_m"], table["current_A"], table["B_mean_abs_T"]
    if rows is not None:
        h, i, b = h[rows], i[rows], b[rows]
    linear = fit_linear(h, i, b)
    return {"linear": linear, "nonlinear": fit_nonlinear(h, i, b, start=linear)}


# The paper's constants have one source, the induction law of the run-up
from dynamics.film.law import PAPER_X1, PAPER_X2, PAPER_X2_PRINTED  # noqa: E402,F401

X2_READING = (f"the paper prints X2 = {PAPER_X2_PRINTED} A T^-1 m^-1; read literally (per metre) "
              "X2 h would be below 1 % of X1 over the whole sweep and B would not depend on h, "
              "against the paper's figure 8 and text; a circuit estimate 1/(mu0 * 5 * 240) = 663 "
              f"A/(T m) shows the value is per millimetre: X2 = {PAPER_X2_PRINTED} A/(T mm) = "
              f"{PAPER_X2:.1f} A/(T m)")

PAPER_TARGET = 0.20
"""Largest relative difference |X - X_paper| / X_paper of a fitted constant (X1, X2) that counts
as reproducing the paper's: the acceptance band for the default geometry. The compare stage and
the report's findings judge by it."""
