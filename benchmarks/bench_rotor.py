"""Wall time of the rotor run-up example (issues 5, 15): target, the three cases in <= 4 s.

Prints, in one run:
- for each of the three cases (1 A, 2 A, controlled) with the compiled right-hand side
  (dynamics/film/kernel.py): wall time, simulated seconds per wall second, right-hand-side and
  Jacobian evaluations, RHS evaluations per second, and the peak amplitude;
- the same with the numpy damper of before the kernel (the baseline kept in
  benchmarks/bench_damper.py) through the generic Python right-hand side: the ratio, and the
  relative change of the peaks between the two;
- with --more: the integrators compared on the 1 A case of the quick profile, and the
  convergence of the peak amplitudes (tolerances tenfold tighter, kappa tenfold larger).

Run by hand:  python benchmarks/bench_rotor.py  (about 30 s; --more: a few minutes)
"""

import argparse
import dataclasses
import os
import sys
import time

import numpy as np

from dynamics import example
from dynamics.rotor import response
from dynamics.rotor.integrate import IntegratorSettings, integrate, outputs
from dynamics.rotor.runup import RunUp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_damper import NumpyDamper  # noqa: E402

SETTINGS = IntegratorSettings(method="LSODA", rtol=example.RTOL.value, atol=example.ATOL.value,
                              record_interval=example.RECORD.value,
                              max_step=example.MAX_STEP.value)


@dataclasses.dataclass(frozen=True)
class BaselineDamper:
    """Today's numpy damper force behind the generic right-hand side (the baseline)."""

    numpy: object
    clearance: float

    def force(self, *args):
        return self.numpy.force(*args)


def run(current, settings=SETTINGS, kappa=None, time_scale=1.0, baseline=False):
    damper = example.damper_example(kappa=kappa)
    if baseline:
        damper = BaselineDamper(NumpyDamper(damper), damper.clearance)
    system = RunUp(example.rotor_example(), (damper, damper), example.speed_example(time_scale),
                   current)
    start, cpu = time.perf_counter(), time.process_time()
    result = integrate(system, example.end_time_example(time_scale), settings)
    wall = time.perf_counter() - start
    result.cpu_time = time.process_time() - cpu     # the machine is shared: CPU time as well
    start = time.perf_counter()
    columns = outputs(system, result)
    return result, wall, time.perf_counter() - start, columns


def cases_table(baseline=False):
    label = "numpy baseline (generic RHS)" if baseline else "compiled RHS"
    print(f"{label}:")
    print(f"{'case':<11} {'wall s':>7} {'sim s/wall s':>12} {'RHS':>6} {'Jac':>5} "
          f"{'RHS/s':>8} {'outputs s':>9} {'peak um':>10}")
    peaks, total, rhs_total, integration, cpu = {}, 0.0, 0, 0.0, 0.0
    for name, current in example.current_cases().items():
        result, wall, t_out, columns = run(current, baseline=baseline)
        total += wall + t_out
        integration += wall
        cpu += result.cpu_time
        rhs_total += result.n_rhs + 9 * result.n_jac
        peaks[name] = response.peak(columns)["peak_amplitude_m"]
        print(f"{name:<11} {wall:7.2f} {result.time[-1] / wall:12.3f} {result.n_rhs:6d} "
              f"{result.n_jac:5d} {(result.n_rhs + 9 * result.n_jac) / wall:8.0f} "
              f"{t_out:9.2f} {peaks[name] * 1e6:10.5f}")
    print(f"three cases: integration {integration:.2f} s (CPU {cpu:.2f} s), with their outputs "
          f"{total:.2f} s; "
          f"right-hand sides (a Jacobian counts 9) per second of integration: "
          f"{rhs_total / integration:,.0f}")
    return peaks, total, cpu


def integrators():
    damper = example.damper_example()
    y, v = np.full(2, 1e-4), np.full(2, 0.02)
    calls = 200
    start = time.perf_counter()
    for _ in range(calls):
        damper.force(y, -y, v, -v, 1.0)
    one = (time.perf_counter() - start) / calls
    print(f"one damper call for both supports: {one * 1e6:.0f} us")
    print("integrators on the 1 A case, quick profile (0.9 s simulated):")
    reference = None
    for method in ("LSODA", "Radau", "BDF", "DOP853"):
        result, wall, _, columns = run(example.current_cases()["low"],
                                       dataclasses.replace(SETTINGS, method=method),
                                       time_scale=0.25)
        peak = response.peak(columns)["peak_amplitude_m"]
        reference = reference or wall
        print(f"  {method:<7} wall {wall:6.2f} s ({wall / reference:5.2f} x LSODA)  RHS "
              f"{result.n_rhs:6d}  Jac {result.n_jac:5d}  "
              f"peak {peak * 1e6:.2f} um")


def convergence(peaks):
    for label, kwargs in (("tolerances / 10", {"settings": SETTINGS.tightened(10.0)}),
                          ("kappa x 10", {"kappa": 10 * example.KAPPA.value})):
        changes = []
        for name, current in example.current_cases().items():
            _, _, _, columns = run(current, **kwargs)
            changes.append(response.peak(columns)["peak_amplitude_m"] / peaks[name] - 1.0)
        text = ", ".join(f"{n} {100 * c:+.3f} %" for n, c in zip(peaks, changes))
        print(f"peak amplitude change with {label}: {text} (issue: < 2 %)")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--more", action="store_true", help="integrators and convergence too")
    args = parser.parse_args()
    run(example.current_cases()["low"], time_scale=0.01)     # loads the cached kernel
    peaks, total, integration = cases_table()
    old_peaks, old_total, old_integration = cases_table(baseline=True)
    print(f"three-case integration, CPU time: compiled {integration:.2f} s, numpy baseline "
          f"{old_integration:.2f} s: {old_integration / integration:.1f} x faster (target <= 4 s)")
    print(f"three-case wall time with outputs: compiled {total:.2f} s, numpy baseline "
          f"{old_total:.2f} s: {old_total / total:.1f} x faster")
    print("peak amplitude, compiled vs baseline: " + ", ".join(
        f"{n} {peaks[n] / old_peaks[n] - 1:+.1e}" for n in peaks))
    if args.more:
        integrators()
        convergence(peaks)
