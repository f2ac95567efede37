"""A flexible rotor in ROSS on two MR squeeze-film dampers, at a low and a high current.

    pip install '.[ross]'
    python examples/ross_flexible.py out/ross_flexible

The rotor: a steel Timoshenko shaft (1 m, 40 mm, 10 elements) carrying two 10 kg discs at
0.3 m and 0.7 m, on two supports at its ends; each support is the study's cage spring in
parallel with the study's MR film (``mrcal.ross_bearing``: K_eq, C_eq of the circular
centred orbit, docs/theory.md §12). The film's coefficients depend on the orbit, so the orbit
at each speed is found by harmonic balance: the unbalance response with the coefficients at the
orbits it gives, until the response reproduces the orbits assumed within 0.5 %.

Writes into the folder given on the command line:
- ``campbell_low_current.png``, ``campbell_high_current.png``: damped whirl frequencies against
  speed, coloured by logarithmic decrement, with the synchronous line;
- ``unbalance_response.png``: orbit radius at a support and at a disc against speed, for both
  currents; and prints the critical speeds and peak orbits.
"""

import sys
from pathlib import Path

import numpy as np

import mrcal
from mrcal.ross_export import require_ross

SPEEDS = np.linspace(10.0, 600.0, 60)         # rad/s; the film needs a whirl > 0
CURRENTS = {"low": 0.0, "high": 2.0}           # A
UNBALANCE = 2e-4 * 10.0                         # kg m at the first disc: 10 kg at 0.2 mm
SUPPORT_NODES = (0, 10)
DISC_NODES = (3, 7)
TOLERANCE = 0.005       # |log(response orbit / assumed orbit)|: the orbits agree within 0.5 %
LOG_DEC_SCALE = 3.0     # top of the colour scale: above it a mode is all but overdamped
SMALLEST_ORBIT = 1e-4   # clearances: the floor of the balance (0.1 um, below any run's noise)


def shaft_and_discs(ross):
    steel = ross.Material(name="steel_example", rho=7810.0, E=211e9, G_s=81.2e9)
    shaft = [ross.ShaftElement(L=0.1, idl=0.0, odl=0.04, material=steel, n=i,
                               shear_effects=True, rotary_inertia=True, gyroscopic=True)
             for i in range(10)]
    discs = [ross.DiskElement.from_geometry(n=n, material=steel, width=0.04, i_d=0.04,
                                            o_d=0.2) for n in DISC_NODES]
    return shaft, discs


def rotor_on_films(ross, study, current, orbits):
    """The ROSS rotor with each support's element at its orbit radius per speed (m)."""
    shaft, discs = shaft_and_discs(ross)
    bearings = [mrcal.ross_bearing(study, orbit=orbit, current=current, speeds=SPEEDS, node=n,
                                   support=i)
                for i, (n, orbit) in enumerate(zip(SUPPORT_NODES, orbits))]
    return ross.Rotor(shaft, discs, bearings)


def support_orbits(rotor):
    """Orbit radius at each support (m, per speed) of the steady unbalance response."""
    response = rotor.run_unbalance_response(DISC_NODES[0], UNBALANCE, 0.0, frequency=SPEEDS)
    dof = rotor.number_dof
    return response, [np.hypot(abs(response.forced_resp[dof * n]),
                               abs(response.forced_resp[dof * n + 1])) / np.sqrt(2)
                      for n in SUPPORT_NODES]


def balanced(ross, study, current, clearance):
    """Harmonic balance of the support orbits: (rotor, response, orbits).

    Solves log R(x) = x per speed and support, x = log(orbit), R the unbalance response with
    the films' coefficients at exp(x): secant steps where the residual falls with x (the
    coupling between the supports is left to the iteration), at most a factor e^3 a pass.
    """
    x = np.log(np.full((2, SPEEDS.size), 0.2 * clearance))
    previous = None
    for _ in range(30):
        rotor = rotor_on_films(ross, study, current, np.exp(x))
        response, orbits = support_orbits(rotor)
        g = np.log(np.clip(orbits, SMALLEST_ORBIT * clearance, 0.9 * clearance)) - x
        if np.abs(g).max() < TOLERANCE:
            return rotor, response, np.exp(x)
        step = g
        if previous is not None:
            dx, dg = x - previous[0], g - previous[1]
            slope = np.divide(dg, dx, out=np.zeros_like(dg), where=dx != 0)
            step = np.where(slope < -0.05, -g / np.where(slope < -0.05, slope, 1.0), g)
        previous = x, g
        x = x + np.clip(step, -3.0, 3.0)
    raise RuntimeError(f"harmonic balance at {current} A did not converge (residual "
                       f"{np.abs(g).max():.2g})")


def campbell_figure(campbell, title):
    from mrcal.report.canvas import subplots

    fig, ax = subplots(figsize=(7, 5))
    wd, dec = np.asarray(campbell.wd), np.asarray(campbell.log_dec)
    for j in range(wd.shape[1]):
        points = ax.scatter(SPEEDS, wd[:, j], c=dec[:, j], cmap="viridis", vmin=0.0,
                            vmax=LOG_DEC_SCALE, s=12)
    ax.plot(SPEEDS, SPEEDS, "k-", lw=0.8, label="synchronous (1x)")
    fig.colorbar(points, ax=ax, extend="max", label="logarithmic decrement [-]")
    ax.set_ylim(0.0, 2.0 * SPEEDS[-1])
    ax.set_xlabel("rotor speed [rad/s]")
    ax.set_ylabel("damped whirl frequency [rad/s]")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def response_figure(results, clearance):
    from mrcal.report.canvas import subplots

    fig, ax = subplots(figsize=(7, 5))
    for (name, (current, rotor, response, orbits)), colour in zip(results.items(), ("C0", "C3")):
        dof = rotor.number_dof
        disc = np.abs(response.forced_resp[dof * DISC_NODES[0]])
        ax.plot(SPEEDS, orbits[0] * 1e6, "-", color=colour, label=f"support B1, {current:g} A")
        ax.plot(SPEEDS, disc * 1e6, "--", color=colour, label=f"disc 1, {current:g} A")
    ax.axhline(clearance * 1e6, color="0.5", lw=0.8, label="clearance")
    ax.set_xlabel("rotor speed [rad/s]")
    ax.set_ylabel("orbit radius [µm]")
    ax.set_title("Unbalance response of the flexible rotor on MR dampers", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python examples/ross_flexible.py OUTPUT_FOLDER", file=sys.stderr)
        return 2
    out = Path(argv[0])
    ross = require_ross()
    study = mrcal.Study.default()
    clearance = study.si("damper")["clearance"]
    out.mkdir(parents=True, exist_ok=True)
    results = {}
    for name, current in CURRENTS.items():
        rotor, response, orbits = balanced(ross, study, current, clearance)
        campbell = rotor.run_campbell(SPEEDS, frequencies=6)
        results[name] = (current, rotor, response, orbits)
        wd, whirl = np.asarray(campbell.wd), np.asarray(campbell.whirl_values)
        crossings = [SPEEDS[j] for k in range(wd.shape[1]) for j in range(len(SPEEDS) - 1)
                     if whirl[j, k] == 0.0 and (wd[j, k] - SPEEDS[j]) * (wd[j + 1, k] -
                                                                          SPEEDS[j + 1]) < 0]
        near = ", ".join(f"{w:.0f}" for w in sorted(crossings)) or "none"
        print(f"{current:g} A: forward critical speeds near {near} rad/s; peak "
              f"support orbit {max(o.max() for o in orbits) * 1e6:.1f} um")
        campbell_figure(campbell, f"Campbell diagram on MR dampers at {current:g} A").savefig(
            out / f"campbell_{name}_current.png", dpi=120, bbox_inches="tight")
    response_figure(results, clearance).savefig(out / "unbalance_response.png", dpi=120,
                                                bbox_inches="tight")
    print(f"figures written to {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
