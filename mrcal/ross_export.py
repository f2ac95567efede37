"""mrcal's supports and rigid rotor in ROSS's terms (the optional ``ross`` extra).

ROSS (``ross-rotordynamics``) is imported only here, and only when called: the package never
needs it. ``pip install 'mrcal-sfd[ross]'`` installs ROSS 2.3 with plotly < 6: ROSS 3.x needs
Python >= 3.12, and ROSS 2.3 fails to import with plotly >= 6 (its plot template names the
removed ``scattermapbox``).
"""

import importlib

import numpy as np

EXTRA_HINT = ("needs ROSS, the optional 'ross' extra: pip install 'mrcal-sfd[ross]' "
              "(ross-rotordynamics 2.3 with plotly < 6)")

# a practically rigid, massless shaft: E 1e5 x steel keeps its bending modes far above any
# rigid-body mode (the peer rotor's shaft of benchmarks/bench_peers.py, issue 15)
RIGID_SHAFT = {"name": "practically_rigid", "rho": 1e-3, "E": 2.1e16, "G_s": 8.1e15}
RIGID_SHAFT_DIAMETER = 0.05   # m; immaterial for a massless rigid shaft


def require_ross():
    """The ``ross`` module; ImportError naming the extra when it is missing or broken."""
    try:
        return importlib.import_module("ross")
    except Exception as error:   # a missing ROSS, or ROSS 2.3 failing under plotly >= 6
        raise ImportError(f"{EXTRA_HINT}; importing it failed: {error}") from error


def bearing_element(node, stiffness, damping, speeds=None, tag=None):
    """An isotropic ROSS ``BearingElement``: stiffness (N/m) and damping (N s/m) in parallel.

    Parameters
    ----------
    node : int
        ROSS node of the support.
    stiffness, damping : float or ndarray, shape (n,)
        Direct coefficients, the same in both lateral directions; no cross-coupling.
    speeds : ndarray, shape (n,), optional
        Rotor speeds (rad/s) of speed-dependent coefficients (ROSS interpolates between them).
    tag : str, optional
    """
    ross = require_ross()
    k, c = np.atleast_1d(stiffness).astype(float), np.atleast_1d(damping).astype(float)
    if speeds is None:
        return ross.BearingElement(n=node, kxx=float(k[0]), kyy=float(k[0]), cxx=float(c[0]),
                                   cyy=float(c[0]), tag=tag)
    return ross.BearingElement(n=node, kxx=k, kyy=k, cxx=c, cyy=c,
                               frequency=np.asarray(speeds, dtype=float), tag=tag)


def rigid_rotor_model(rotor, bearings):
    """ROSS model of mrcal's rigid rotor: a disk (m, J_D, J_A) at the centre of gravity on a
    practically rigid, massless shaft whose nodes 0 and 2 are the supports B1, B2.

    Parameters
    ----------
    rotor : dynamics.RigidRotor
        Its imbalance is not part of the model (ROSS takes it per analysis, at node 1).
    bearings : sequence of two ROSS bearing elements, or callables ``node -> element``
        The supports B1 (node 0) and B2 (node 2).

    Returns
    -------
    ross.Rotor
    """
    ross = require_ross()
    stiff = ross.Material(**RIGID_SHAFT)
    x1, x2 = rotor.support_positions
    if not x1 < 0.0 < x2:
        raise ValueError(f"the ROSS model puts B1 left and B2 right of the centre of gravity; "
                         f"got support positions {rotor.support_positions} m")
    shaft = [ross.ShaftElement(L=-x1, idl=0.0, odl=RIGID_SHAFT_DIAMETER, material=stiff, n=0),
             ross.ShaftElement(L=x2, idl=0.0, odl=RIGID_SHAFT_DIAMETER, material=stiff, n=1)]
    disk = [ross.DiskElement(n=1, m=rotor.mass, Id=rotor.diametral_inertia,
                             Ip=rotor.axial_inertia)]
    elements = [b(n) if callable(b) else b for n, b in zip((0, 2), bearings)]
    return ross.Rotor(shaft, disk, elements)
