"""Short magnetorheological squeeze-film damper: the film force of paper section 2, equations 1-10.

Sign convention (derived in docs/theory.md §3 and here): h = c - y cos(phi) - z sin(phi), hdot = dh/dt
= -vy cos(phi) - vz sin(phi). Mass conservation in the short film gives the axial flow q = -hdot Z;
a Bingham slit carries q only if |p'| > 2 tau_y / h, and for Z > 0 p' has the sign of hdot, with
G = |p'| the largest root of  h^3 G^3 - 3 (h^2 tau_y + 4 eta |hdot| Z) G^2 + 4 tau_y^3 = 0.
The paper prints this as eq. (1) "for hdot > 0", whose physical root is p' = -G < 0, and eq. (2)
"for hdot < 0", root p' = +G. On Z > 0 with hdot = dh/dt inside the equations, eq. (1) is right
for hdot < 0 and eq. (2) for hdot > 0: the printed labels are swapped; they hold on the half Z < 0
(where p' changes sign). Replacing hdot by the closing velocity -dh/dt everywhere does not
repair them (the viscous term then enters with the wrong sign). tests/test_damper.py and
tests/test_bingham.py check the choice: cubic residual, |p'| >= 2 tau_y / h, sign of p' against
hdot, the limit tau_y -> 0.

Zero squeeze velocity: a Bingham film at rest is a rigid plug that can carry any load up to its
yield envelope; the force is set-valued there and its limit as |v| -> 0 depends on the direction of
v. ``force`` returns 0 N at v = 0 exactly (the centre of the set, sign(0) = 0), and the pressure
is p_A. The bilinear model (:class:`BilinearBingham`) is continuous there: F -> 0 linearly with v.

Current: the yield-stress law depends on |B| only (tau_y = k_tau B^2 for the paper's), so the
sign of the current does not matter and a negative current is accepted: it gives the same force
as its magnitude.

Accuracy of the circumferential quadrature (``nodes`` = 16, the default), MEASURED as the worst
relative force error against the same film at 400 nodes (converged: 400 and 800 nodes agree to
1e-10, and so does adaptive quadrature, tests/test_damper_contact.py) on 800 random states per
band (``accuracy`` in benchmarks/bench_damper.py: speeds 1 mm/s ... 1 m/s in any direction,
currents 0 ... 2 A, the example damper and the test-rig damper, tau_y up to 0.6 and 80 kPa):

=====================  =================  ====================
rheology               e/c in [0, 0.9]    e/c in [0.9, 0.999]
=====================  =================  ====================
Bingham                7.7e-6             2.8e-7
bilinear, kappa 1e2    6.0e-6             6.3e-6
bilinear, kappa 1e3    5.4e-6             2.2e-6
bilinear, kappa 1e4    4.6e-6             5.2e-6
=====================  =================  ====================

The stated accuracy is therefore 1e-5 (Bingham) and 5e-5 (bilinear) at every eccentricity up to
contact. Below NEAR_CONTACT the bilinear film at the default ``nodes`` takes the onset-mapped rule
of :mod:`dynamics.film.quadrature` (roots refined by false position, one cosh-mapped panel past
each yield onset, a sinh map into the thinnest film above e/c = 0.75; 136 nodes at the
benchmark's state), which replaced geometric ladders of 4 panels at each zero of hdot (2.1e-5,
6.6e-6, 8.4e-6 for kappa 1e2, 1e3, 1e4 at 2.3 times the cost; 18 000 further random states of
the same kind below 0.9 c: worst 2.2e-5, and 1.4e-5 on the benchmark's 10 000 run-up-like
states); other ``nodes`` (the 400-node reference) keep the ladders.
Above NEAR_CONTACT = 0.9 c the load peaks like 1/h^3 over a width ~ sqrt(2 (1 - e/c))
about the thinnest film; there the panels are graded into it (``quadrature.thin_film_edges``) and
the cavitation and yield edges are located on NEAR_SAMPLES times more samples. Without this the
error was 3.7e-4 at 0.95 c, 8.5e-2 at 0.99 c and 1.7 at 0.999 c (Bingham; bilinear 9.1e-5,
4.5e-2, 0.82). The onset-mapped rule is not used there: it errs by 2.5e-4 ... 9e-2 above 0.9 c.

Implementation: when the rheology, the induction law and the yield-stress law each have a
compiled form (their ``compiled()`` methods, :mod:`dynamics.film.compiled_laws`: the built-in
rheologies, the paper's and the tabulated law, the quadratic and the tabulated yield stress), the
force is the compiled kernel :func:`dynamics.film.kernel.mr_force`, one loop per state (measured
13-15 us a state for Bingham, 19 us for the bilinear film, kappa 1e3, with its onset-mapped
rule, 44 us with the ladders it replaced, on a shared 2-core machine:
benchmarks/bench_damper.py). Any other rheology or law (a new Python class) takes the generic
path (:attr:`ShortMRDamper.generic_path` says why, naming the object): the same compiled
quadrature (``quadrature.panel_nodes``, ``quadrature.onset_rule``) places the panels, the same
false-position steps (``quadrature.illinois_steps``) refine the roots, and the rheology's own
array methods give the drops, margins and loads, on all states at once.
"""

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from dynamics.film import compiled_cache, kernel, quadrature
from dynamics.errors import DynamicsError, FilmContactError
from dynamics.film.law import InductionLaw
from dynamics.film.rheology import BilinearBingham, Bingham, compiled_nu

from dynamics.film.kernel import (GRADED_PANELS, NEAR_CONTACT, NEAR_SAMPLES,  # noqa: F401
                                  THIN_PANELS)
from dynamics.summary import Summarised

_SCALARS = (float, int)    # Python numbers go to the one-state kernel as they are

PLUG_VISCOSITY = 1e-200   # Pa s, for plug_limit_forces: the viscous part of the load at 1 m/s
                          # is then ~1e-200 of the plug part (the Newtonian gradient k Z
                          # against 2 tau_y / h); not 0, which the damper refuses


@dataclass(frozen=True)
class ShortMRDamper(Summarised):
    """A short MR squeeze-film damper with an induction law B(h, I).

    Parameters
    ----------
    radius : float
        Journal (inner ring) radius R, m.
    length : float
        Damper length L, m.
    clearance : float
        Radial clearance c (film thickness when centred), m.
    viscosity : float
        Dynamic viscosity eta of the MR fluid (plastic viscosity), Pa s.
    law : InductionLaw
        B(h, I), T.
    yield_stress : YieldStressLaw
        The fluid's yield-stress law, ``tau_y(B) -> Pa`` (:mod:`dynamics.film.yield_stress`):
        ``QuadraticYieldStress(k_tau)``, the paper's tau_y = k_tau B^2, is one law among others
        (a table, a commercial fluid's published curve, a user's class).
    p_ambient : float
        Pressure p_A at both ends, Pa.
    p_cavitation : float
        Pressure in cavitated regions, Pa (<= p_ambient).
    rheology : Rheology
        The film's constitutive law (:mod:`dynamics.film.rheology`): ``Bingham()`` (the paper)
        or, the default as on the command line, ``BilinearBingham(kappa=1000)`` (regularised:
        the unyielded core flows as a Newtonian fluid of viscosity kappa * eta; smooth in the
        velocity, for stiff integrators).
    nodes : int
        Gauss nodes per circumferential panel (3 panels per half arc; 2 nodes + 1 uniform samples
        per half arc, NEAR_SAMPLES times more near contact, locate the cavitation edges and, for
        a rheology with a yield layer, the yield onsets, which get 4 graded panels each; above
        0.9 c, 2 THIN_PANELS + 2 more graded into the thinnest film). With 16 (the default) a
        rheology with a yield layer takes the onset-mapped rule below 0.9 c instead
        (``quadrature.ONSET_RULE_NODES``; 2 ONSET_SAMPLES + 1 samples per half arc). The
        accuracy with 16 is measured in the module docstring: worst 7.7e-6 (Bingham) and 6.3e-6
        (bilinear).
    """

    SUMMARY = {"radius": "m", "length": "m", "clearance": "m", "viscosity": "Pa_s",
               "p_ambient": "Pa", "p_cavitation": "Pa", "nodes": "", "rheology": "",
               "yield_stress": "", "law": ""}

    radius: float
    length: float
    clearance: float
    viscosity: float
    law: InductionLaw
    yield_stress: object
    p_ambient: float
    p_cavitation: float
    rheology: object = field(default_factory=BilinearBingham)
    nodes: int = 16
    _rules: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        for name in ("radius", "length", "clearance", "viscosity"):
            _check_number(name, getattr(self, name), minimum=0.0, strict=True)
        for name in ("p_ambient", "p_cavitation"):
            _check_number(name, getattr(self, name))
        if self.p_cavitation > self.p_ambient:
            raise DynamicsError("p_cavitation", f"{self.p_cavitation} Pa exceeds p_ambient "
                                f"{self.p_ambient} Pa: the ends could not feed the film")
        for method in ("centre_drop", "film_load"):
            if not callable(getattr(self.rheology, method, None)):
                raise DynamicsError("rheology", f"needs a method {method}, got "
                                    f"{self.rheology!r}")
        if not isinstance(self.nodes, (int, np.integer)) or isinstance(self.nodes, bool) \
                or self.nodes < 2:
            raise DynamicsError("nodes", f"must be an integer >= 2, got {self.nodes!r}")
        if not callable(getattr(self.law, "B", None)):
            raise DynamicsError("law", f"needs a method B(h, current), got {self.law!r}")
        if not callable(getattr(self.yield_stress, "tau_y", None)):
            raise DynamicsError("yield_stress", f"needs a method tau_y(B), got "
                                f"{self.yield_stress!r}")
        rule = quadrature.smoothstep_rule(int(self.nodes))
        layer = self._yield_layer
        # samples for the cavitation edges (suction arc) and the yield onsets (whole circle);
        # near contact the suction and the yield margin vary over the thin film's width: more
        samples = {thin: self._samples(int(self.nodes) * (NEAR_SAMPLES if thin else 1), layer)
                   for thin in (False, True)}
        if self._onset_rule:      # its roots are refined: fewer samples away from contact
            samples[False] = self._samples(quadrature.ONSET_SAMPLES, layer)
        object.__setattr__(self, "_rules", (rule, samples, self._compiled_parameters()))

    def _compiled_parameters(self):
        """The kernel's parameter vector (``kernel.MR_*``, then the laws' vectors), or None
        without a compiled kernel (see :attr:`generic_path`)."""
        nu, law, stress = self._compiled_parts()
        if nu is None or law is None or stress is None:
            return None
        p = np.empty(kernel.MR_SIZE)
        p[[kernel.MR_RADIUS, kernel.MR_LENGTH, kernel.MR_CLEARANCE, kernel.MR_VISCOSITY,
           kernel.MR_LAW_KIND, kernel.MR_LAW_AT, kernel.MR_STRESS_KIND, kernel.MR_STRESS_AT,
           kernel.MR_P_AMBIENT, kernel.MR_P_CAVITATION, kernel.MR_NU, kernel.MR_YIELD_LAYER,
           kernel.MR_ONSET_RULE]] = (
            self.radius, self.length, self.clearance, self.viscosity, law.kind,
            kernel.MR_SIZE, stress.kind, kernel.MR_SIZE + law.data.size, self.p_ambient,
            self.p_cavitation, nu, float(self._yield_layer), float(self._onset_rule))
        return np.concatenate((p, law.data, stress.data))

    def _compiled_parts(self):
        """The compiled forms of the rheology (nu), the induction law and the yield-stress law
        (their ``compiled()``, None where an object has none)."""
        def form(obj):
            method = getattr(obj, "compiled", None)
            return method() if callable(method) else None
        return compiled_nu(self.rheology), form(self.law), form(self.yield_stress)

    @property
    def generic_path(self):
        """None when the force is computed in the compiled kernel; else why not, naming the
        object without a compiled form (a rheology, induction law or yield-stress law)."""
        parts = zip(("rheology", "induction law", "yield-stress law"),
                    (self.rheology, self.law, self.yield_stress), self._compiled_parts())
        missing = [f"the {role} {obj!r}" for role, obj, form in parts if form is None]
        if not missing:
            return None
        return f"{' and '.join(missing)} {'has' if len(missing) == 1 else 'have'} no compiled form"

    def compiled_support(self):
        """(kernel.MR_DAMPER, parameters, rule) for the rotor kernel
        (:func:`dynamics.film.kernel.rotor_rhs`), or None without a compiled kernel or for a
        subclass that changes ``force``."""
        arguments = self._kernel_arguments()
        if arguments is None or type(self).force is not ShortMRDamper.force:
            return None
        # a run-up is about to call the kernel: say so if that compiles it (said here and on the
        # vectorised path, not when a damper is merely built: a refused command builds them)
        compiled_cache.announce_compile()
        return (kernel.MR_DAMPER, *arguments)

    def _kernel_arguments(self):
        """(parameters, (t, wt, samples far from, near contact)) for
        :func:`dynamics.film.kernel.mr_force`, or None when the rheology or the law has no
        compiled kernel (then ``force`` takes the generic path)."""
        (t, wt), samples, p = self._rules
        if p is None:
            return None
        return p, (t, wt, samples[False], samples[True])

    @staticmethod
    def _samples(count, graded):
        """Uniform sample angles (rad): 2 count + 1 over the suction arc [0, pi], and as many
        again over the squeeze arc if the yield onsets are to be located."""
        return np.linspace(0.0, 2 * np.pi if graded else np.pi,
                           4 * count + 1 if graded else 2 * count + 1)

    @property
    def _yield_layer(self):
        """Whether the rheology has a yield-onset layer to grade panels into."""
        return callable(getattr(self.rheology, "yield_margin", None))

    @property
    def _onset_rule(self):
        """Whether the film takes the onset-mapped rule below NEAR_CONTACT (a yield layer at
        the default ``nodes``; other node counts, as for convergence studies, keep the graded
        ladders)."""
        return self._yield_layer and int(self.nodes) == quadrature.ONSET_RULE_NODES

    @property
    def model(self):
        """The rheology's name ("bilinear", "bingham", ...), as in the configuration."""
        return self.rheology.name

    def force(self, y, z, vy, vz, current):
        """Film force on the journal (eq. 10), N.

        Parameters
        ----------
        y, z : float or ndarray
            Journal displacement in the damper, m; ``hypot(y, z) < clearance``.
        vy, vz : float or ndarray
            Journal velocity, m/s.
        current : float or ndarray
            Coil current, A (its sign is irrelevant: B^2 enters).

        Returns
        -------
        Fy, Fz : float or ndarray
            Force components, N, of the broadcast shape of the inputs.

        Raises
        ------
        DynamicsError
            A NaN or infinite input (``field`` names it).
        FilmContactError
            The film closes somewhere (h <= 0); the message names the state.
        """
        arguments = self._kernel_arguments()
        if arguments is None:
            return self._generic_force(y, z, vy, vz, current)
        p, rule = arguments
        if (type(y) in _SCALARS and type(z) in _SCALARS and type(vy) in _SCALARS
                and type(vz) in _SCALARS and type(current) in _SCALARS):   # no generator: 0.3 us
            fy, fz, status = kernel.mr_force_checked(p, *rule, y, z, vy, vz, current)
            if status != kernel.OK:
                self._states(y, z, vy, vz, current)        # raises, naming the state
            return fy, fz
        arrays = np.broadcast_arrays(*(np.asarray(x, dtype=float)
                                       for x in (y, z, vy, vz, current)))
        shape = arrays[0].shape
        flat = [np.ascontiguousarray(x).ravel() for x in arrays]
        fy, fz = np.empty(flat[0].size), np.empty(flat[0].size)
        compiled_cache.announce_compile()
        if kernel.mr_forces(p, *rule, *flat, fy, fz) != kernel.OK:
            self._states(*flat)                              # raises, naming the state
        if shape == ():
            return float(fy[0]), float(fz[0])
        return fy.reshape(shape), fz.reshape(shape)

    def _generic_force(self, y, z, vy, vz, current):
        """``force`` for a rheology or law without a compiled kernel: the compiled quadrature
        with the rheology's array methods."""
        state, shape, eccentricity = self._states(y, z, vy, vz, current)
        sums = self._sums(state, eccentricity > NEAR_CONTACT * self.clearance)
        fy, fz = -self.radius * sums
        if shape == ():
            return float(fy[0]), float(fz[0])
        return fy.reshape(shape), fz.reshape(shape)

    def pressure(self, phi, Z, y, z, vy, vz, current):
        """Film pressure p_d(phi, Z) of one state, Pa, for plots.

        Parameters
        ----------
        phi : ndarray
            Circumferential angles, rad.
        Z : ndarray
            Axial positions from the middle plane, m, |Z| <= length / 2.
        y, z, vy, vz, current : float
            The state, as in ``force``.

        Returns
        -------
        ndarray, shape (len(phi), len(Z))
        """
        (y, z, vy, vz, current), _, _ = self._states(y, z, vy, vz, current)
        phi = np.asarray(phi, dtype=float)[:, None]
        zeta = np.minimum(np.abs(np.asarray(Z, dtype=float)), self.length / 2)[None, :]
        h, tau_y, hdot = self.film_state(np.cos(phi), np.sin(phi), y, z, vy, vz, current)
        drop_end = self.rheology.centre_drop(h, tau_y, self.viscosity, hdot, self.length / 2)
        drop_z = self.rheology.centre_drop(h, tau_y, self.viscosity, hdot, zeta)
        p = self.p_ambient - np.sign(hdot) * (drop_end - drop_z)
        return np.maximum(p, self.p_cavitation)

    def linearised(self, y, z, vy, vz, current, step=1e-3):
        """Stiffness and damping of the film about a state, by central differences.

        K = -dF/d(y, z) (N/m) and C = -dF/d(vy, vz) (N s/m), 2 x 2 each; the steps are
        ``step * clearance`` and ``step * max(|v|, clearance * 1 rad/s)``. At v = 0 the Bingham
        force is not differentiable (see the module docstring): use the bilinear model there.
        """
        dx = step * self.clearance
        dv = step * max(float(np.hypot(vy, vz)), self.clearance)
        steps = np.array([dx, dx, dv, dv])
        base = np.array([y, z, vy, vz], dtype=float)
        states = np.concatenate([base + np.diag(steps), base - np.diag(steps)]).T   # (4, 8)
        f = np.array(self.force(*states, current))                                  # (2, 8)
        jac = -(f[:, :4] - f[:, 4:]) / (2 * steps)
        return jac[:, :2], jac[:, 2:]

    def _states(self, y, z, vy, vz, current):
        """States (5, M), their shape and eccentricities (m); raises on a bad state."""
        try:
            stack = np.array((y, z, vy, vz, current), dtype=float)
        except ValueError:                      # shapes differ: broadcast them first
            stack = np.array(np.broadcast_arrays(*(np.asarray(x, dtype=float)
                                                   for x in (y, z, vy, vz, current))))
        shape = stack.shape[1:]
        flat = stack.reshape(5, -1)
        if not np.isfinite(flat).all():
            for name, x in zip(("y", "z", "vy", "vz", "current"), flat):
                bad = np.flatnonzero(~np.isfinite(x))
                if bad.size:
                    raise DynamicsError(name, f"must be finite, got {x[bad[0]]} (state {bad[0]})")
        eccentricity = np.hypot(flat[0], flat[1])
        closed = eccentricity >= self.clearance
        if np.any(closed):
            i = int(np.flatnonzero(closed)[0])
            raise FilmContactError(
                f"film closed (h <= 0): journal at y = {flat[0][i]:.6g} m, z = {flat[1][i]:.6g} m, "
                f"eccentricity {eccentricity[i]:.6g} m >= clearance {self.clearance:.6g} m "
                f"(state {i} of {eccentricity.size})")
        return flat, shape, eccentricity

    def _sums(self, state, near):
        """Sums of load cos and load sin over the nodes, shape (2, M), for states (5, M); the
        states ``near`` contact (mask, shape (M,)) with panels graded into the thinnest film."""
        sums = np.empty((2, state.shape[1]))
        for members, thin_film in ((np.flatnonzero(~near), False), (np.flatnonzero(near), True)):
            if members.size:
                load, trig = self._film(*state[:, members], thin_film=thin_film)
                sums[:, members] = (load * trig).sum(axis=-1)   # trig = (cos, sin) at the nodes
        return sums

    def film_state(self, cos, sin, y, z, vy, vz, current):
        """Film thickness h (m), yield stress tau_y (Pa) and squeeze velocity hdot (m/s).

        Parameters
        ----------
        cos, sin : ndarray, shape (M, n)
            Cosine and sine of the circumferential angles, one row per state.
        y, z, vy, vz, current : ndarray, shape (M,)
            The states (m, m, m/s, m/s, A).

        Returns
        -------
        h, tau_y, hdot : ndarray, shape (M, n)
        """
        h = self.clearance - y[:, None] * cos - z[:, None] * sin
        hdot = -vy[:, None] * cos - vz[:, None] * sin
        b = self.law.B(h, current[:, None])
        return h, self.yield_stress.tau_y(b), hdot

    def plug_limit_forces(self, y, z, angles, current):
        """Plug-limit film forces F_0(e) = lim F(y, z, s e, I) as s -> 0+, N, for the velocity
        directions e = (cos angle, sin angle): the boundary of the friction set of the Bingham
        film at rest (docs/theory.md §8). Evaluated as the film of negligible viscosity
        (PLUG_VISCOSITY) at a unit velocity: only sign(hdot) then matters.

        Parameters
        ----------
        y, z : float
            Journal displacement, m.
        angles : ndarray, shape (n,)
            Directions of the velocity, rad.
        current : float
            Coil current, A.

        Returns
        -------
        Fy, Fz : ndarray, shape (n,)
            N.
        """
        plug = dataclasses.replace(self, viscosity=PLUG_VISCOSITY, rheology=Bingham())
        angles = np.asarray(angles, dtype=float)
        return plug.force(np.full(angles.shape, y), np.full(angles.shape, z), np.cos(angles),
                          np.sin(angles), current)

    def _film(self, y, z, vy, vz, current, thin_film=False):
        """Film load (Pa m) times weight (rad) at the nodes, shape (M, N), and (cos, sin) there,
        shape (2, M, N), by the rheology's array methods (the generic path); ``thin_film``
        grades panels into the thinnest film."""
        psi = np.arctan2(vz, vy)[:, None] + np.pi / 2          # start of the suction arc
        drop_cav = self.p_ambient - self.p_cavitation
        half, eta, law = self.length / 2, self.viscosity, self.rheology
        (t, wt), sample_sets, _ = self._rules
        samples = sample_sets[thin_film]
        phi = psi + samples
        h, tau_y, hdot = self.film_state(np.cos(phi), np.sin(phi), y, z, vy, vz, current)
        layer = self._yield_layer
        suction = slice(0, (len(samples) - 1) // 2 + 1 if layer else len(samples))
        drop = law.centre_drop(h[:, suction], tau_y[:, suction], eta, hdot[:, suction], half)
        margin = (law.yield_margin(h, tau_y, eta, hdot, half) if layer
                  else np.empty((len(y), 0)))
        excess = np.ascontiguousarray(drop - drop_cav, dtype=float)
        margin = np.ascontiguousarray(margin, dtype=float)
        minimum, ratio = np.arctan2(z, y) - psi[:, 0], np.hypot(y, z) / self.clearance
        if self._onset_rule and not thin_film:
            theta, weight = self._onset_rule_nodes(samples, excess, margin, minimum, ratio, psi,
                                                   y, z, vy, vz, current)
        else:
            count = quadrature.edge_count(layer, GRADED_PANELS, thin_film, THIN_PANELS)
            theta = np.empty((len(y), (count - 1) * len(t)))
            weight = np.empty_like(theta)
            quadrature.panel_nodes(samples, excess, margin, GRADED_PANELS, thin_film, minimum,
                                   ratio, THIN_PANELS, t, wt, theta, weight)
        theta += psi
        trig = np.empty((2,) + theta.shape)
        np.cos(theta, out=trig[0])
        np.sin(theta, out=trig[1])
        h, tau_y, hdot = self.film_state(*trig, y, z, vy, vz, current)
        return weight * law.film_load(h, tau_y, eta, hdot, half, drop_cav), trig

    def _onset_rule_nodes(self, samples, excess, margin, minimum, ratio, psi, y, z, vy, vz,
                          current):
        """Nodes (rad from the start of the suction arc) and weights (rad) of the onset-mapped
        rule, shape (M, ONSET_MAX_NODES) (unused nodes weigh 0): the kernel's root refinement
        (``quadrature.illinois_step``) with the rheology's array methods."""
        m = len(y)
        brackets = np.empty((m, quadrature.BRACKETS, quadrature.B_SIZE))
        quadrature.onset_all_brackets(samples, excess, margin, brackets)
        half, eta, law = self.length / 2, self.viscosity, self.rheology
        drop_cav = self.p_ambient - self.p_cavitation
        for _ in range(quadrature.ONSET_ITERATIONS):
            phi = psi + brackets[:, :, quadrature.B_X]
            h, tau_y, hdot = self.film_state(np.cos(phi), np.sin(phi), y, z, vy, vz, current)
            values = np.empty(phi.shape)      # rows 0, 1 cavitation edges, then yield onsets
            values[:, :2] = law.centre_drop(h[:, :2], tau_y[:, :2], eta, hdot[:, :2],
                                            half) - drop_cav
            values[:, 2:] = -law.yield_margin(h[:, 2:], tau_y[:, 2:], eta, hdot[:, 2:], half)
            quadrature.illinois_steps(brackets, values)
        theta = np.empty((m, quadrature.ONSET_MAX_NODES))
        weight = np.empty_like(theta)
        quadrature.onset_rule(brackets, minimum, ratio, theta, weight)
        return theta, weight


def _check_number(name, value, minimum=None, strict=False):
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)) \
            or not np.isfinite(value):
        raise DynamicsError(name, f"must be a finite number, got {value!r}")
    if minimum is not None and (value < minimum or (strict and value == minimum)):
        relation = ">" if strict else ">="
        raise DynamicsError(name, f"must be {relation} {minimum}, got {value}")
