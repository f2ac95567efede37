"""Cost of the coil drive (current.dynamics = 'rl', docs/theory.md §13).

Prints, in one run:
- the wall time of the chain's pre-integration (Radau, rtol 1e-9) for the paper's controlled
  command on the default coil (1.57 H, 3.84 ohm, 24 V), full profile;
- the controlled run-up (compiled kernel) with the ideal current and with the R-L current: wall
  times and their ratio (the rotor reading the coil's current table);
- one scalar current lookup: the Hermite table against scipy's dense output, and the ratio;
- on a small case (180 rad/s, 0.05 s, a 1 -> 2 A step): rotor and coil in ONE Radau integration
  (12 states) against the coil first and then the rotor (8 states), wall times, their ratio and
  the largest difference of the orbit.

Run by hand:  python benchmarks/bench_coil.py  (about a minute)
"""

import time

import numpy as np
from scipy.integrate import solve_ivp

from dynamics import example
from dynamics.coil import Coil, CoilDrive, ConstantInductance, FluidLag, PIAmplifier
from dynamics.coil.drive import command_breaks
from dynamics.rotor.integrate import integrate
from dynamics.rotor.profiles import ConstantSpeed, CurrentVsTime
from dynamics.rotor.runup import RunUp, _generic_rhs
from mrcal.config.schema.coil import build_drive
from mrcal.config.schema.dynamics import build_law
from mrcal.config.study import Study


def timed(function, *args):
    start = time.perf_counter()
    value = function(*args)
    return value, time.perf_counter() - start


def default_drive():
    study = Study.default().with_values({"current.dynamics": "rl"})
    return build_drive(study, build_law(study))


def run_up(current):
    speed, t_end = example.speed_example(), example.end_time_example()
    system = RunUp(example.rotor_example(), (example.damper_example(),) * 2, speed, current)
    return integrate(system, t_end)


def main():
    drive = default_drive()
    command = example.current_cases()["controlled"]
    speed, t_end = example.speed_example(), example.end_time_example()
    breaks = command_breaks(command, speed, t_end)
    response, chain = timed(drive.response, command, speed, t_end, breaks)
    print(f"chain pre-integration (full profile): {chain:.3f} s, "
          f"{response.solution.ts.size} solver steps")

    run_up(command)  # compile the kernel first
    _, ideal = timed(run_up, command)
    _, rl = timed(run_up, response)
    print(f"controlled run-up: ideal {ideal:.2f} s, R-L {rl:.2f} s (+ chain {chain:.2f} s): "
          f"ratio {(rl + chain) / ideal:.2f}")

    n = 20000
    _, table = timed(lambda: [response.table.at(1.3 + 1e-6 * k) for k in range(n)])
    _, dense = timed(lambda: [response.solution(1.3 + 1e-6 * k) for k in range(n)])
    print(f"scalar current lookup: table {table / n * 1e6:.1f} us, dense output "
          f"{dense / n * 1e6:.1f} us: ratio {dense / table:.1f}")
    joint_against_apart()


def joint_against_apart():
    small_speed, t_end = ConstantSpeed(180.0), 0.05
    step = CurrentVsTime((0.0, 0.01, 0.011), (1.0, 1.0, 2.0))
    coil = Coil(240, 4.0, ConstantInductance(0.05, 240))  # the case of tests/test_coil.py
    drive = CoilDrive(coil, PIAmplifier.designed(coil, 2 * np.pi * 50, 24.0), FluidLag(2e-3))
    rotor, damper = example.rotor_example(), example.damper_example()
    state = {"current": 1.0}
    joint_system = RunUp(rotor, (damper, damper), small_speed,
                         lambda t, omega: state["current"] + 0.0 * np.asarray(omega))

    def joint(t, x):
        state["current"] = float(drive.fluid_current(x[8:]))
        return np.concatenate([_generic_rhs(joint_system, t, x[:8]),
                               drive.rate(x[8:], float(step(t, 180.0)))])

    times = np.linspace(0.0, t_end, 101)
    atol = np.concatenate([np.full(8, 1e-10), [1e-10, 4e-10, 4e-10, 1e-10]])
    options = dict(method="Radau", t_eval=times, rtol=1e-9, max_step=5e-4)
    x0 = np.concatenate([np.zeros(8), drive.steady_state(1.0)])
    together, joint_time = timed(lambda: solve_ivp(joint, (0.0, t_end), x0, atol=atol,
                                                   **options))

    def apart():
        response = drive.response(step, small_speed, t_end,
                                  command_breaks(step, small_speed, t_end))
        system = RunUp(rotor, (damper, damper), small_speed, response)
        return solve_ivp(lambda t, x: _generic_rhs(system, t, x), (0.0, t_end), np.zeros(8),
                         atol=atol[:8], **options)

    separate, apart_time = timed(apart)
    gap = np.abs(separate.y[0] - together.y[0]).max() / np.abs(together.y[0]).max()
    print(f"small case, rotor + coil in one Radau integration: {joint_time:.2f} s "
          f"({together.nfev} rhs); coil first, then rotor: {apart_time:.2f} s "
          f"({separate.nfev} rhs): ratio {joint_time / apart_time:.2f}; orbit differs by "
          f"{gap:.1e} of its amplitude")


if __name__ == "__main__":
    main()
