"""The coil drive (dynamics/coil, docs/theory.md §13): each part against something independent.

Tolerances: the chain is integrated with rtol 1e-9 and atol 1e-10 A (dynamics/coil/drive.py),
so a current of a few amperes is right to ~1e-8 A; the bounds below leave a factor ~10 over that.
"""

import json
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import simpson, solve_ivp

from dynamics import example
from dynamics.coil import (Coil, CoilDrive, ConstantInductance, CopperWire, FluidLag, PIAmplifier,
                           TabulatedFluxLinkage)
from dynamics.coil.drive import command_breaks
from dynamics.rotor.response import peak
from dynamics.rotor.integrate import integrate, outputs
from dynamics.rotor.profiles import ConstantSpeed, CurrentVsTime
from dynamics.rotor.runup import RunUp, _generic_rhs
from mrcal.cli import main
from mrcal.io.output import read_csv
from mrcal.report.coil_figures import figure_coil

TURNS, R = 240, 4.0
STILL = ConstantSpeed(100.0)
# a command that jumps from 0 to far above what the supply can hold within 1 us: the amplifier
# saturates at once and the coil sees a voltage step V_max from t = 0
FLOORED = CurrentVsTime((0.0, 1e-6), (0.0, 100.0))


def saturating_flux():
    """Psi(I) per turn of steel saturating at 2 mWb over an air path of 1 mH (rows to 3 A)."""
    i = np.linspace(0.0, 3.0, 31)
    return TabulatedFluxLinkage(tuple(i), tuple(2e-3 * np.tanh(i / 0.8) + 1e-3 / TURNS * i))


def drive(flux, bandwidth=2 * np.pi * 20, max_voltage=10.0, lag=None):
    coil = Coil(TURNS, R, flux)
    return CoilDrive(coil, PIAmplifier.designed(coil, bandwidth, max_voltage), lag)


def test_voltage_step_on_a_constant_inductance_is_the_rl_closed_form():
    inductance, v = 0.5, 10.0
    response = drive(ConstantInductance(inductance, TURNS), max_voltage=v).response(
        FLOORED, STILL, 0.5, command_breaks(FLOORED, STILL, 0.5))
    t = np.linspace(0.0, 0.5, 201)
    exact = v / R * (1.0 - np.exp(-R * t / inductance))
    # 1e-7 A: the solver's ~1e-8 A plus the 1 ns the amplifier takes to saturate (1e-8 A)
    assert np.abs(response(t, 0.0 * t) - exact).max() < 1e-7
    assert np.allclose(response.columns(t)["coil_voltage_V"][1:], v)


def rk4_voltage_step(coil, v, t_end, steps):
    """I(t_end) of dI/dt = (V - R I) / L_d(I) from 0 by classical Runge-Kutta, fixed steps."""
    f = lambda i: float(coil.current_rate(i, v))  # noqa: E731
    i, h = 0.0, t_end / steps
    for _ in range(steps):
        k1 = f(i)
        k2 = f(i + h / 2 * k1)
        k3 = f(i + h / 2 * k2)
        k4 = f(i + h * k3)
        i += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return i


def test_saturating_coil_against_a_converged_fine_step_reference():
    flux, v, t_end = saturating_flux(), 10.0, 0.05  # at 0.05 s the current is mid-saturation
    d = drive(flux, max_voltage=v)
    fine, finer = (rk4_voltage_step(d.coil, v, t_end, n) for n in (1000, 2000))
    # PCHIP's second derivative jumps at the rows, so RK4 converges below its order: halving
    # the step moves it by < 1e-7 A (measured 8e-8; 4000 and 8000 steps agree with it to 3e-8)
    assert abs(fine - finer) < 1e-7
    response = d.response(FLOORED, STILL, t_end, command_breaks(FLOORED, STILL, t_end))
    assert float(response(t_end, 0.0)) == pytest.approx(finer, abs=2e-7)
    # the steel saturates on the way: the differential inductance falls by more than 3 times
    assert d.coil.inductance(finer) < d.coil.inductance(0.0) / 3


def test_circuit_energy_balance_with_a_saturating_coil():
    """Work of V = R int I^2 dt + change of the stored energy N int I dPsi (not the co-energy)."""
    d = drive(saturating_flux(), max_voltage=30.0)
    command = CurrentVsTime((0.0, 0.01, 0.05), (0.0, 0.0, 1.8))
    response = d.response(command, STILL, 0.3, command_breaks(command, STILL, 0.3))
    t = np.linspace(0.0, 0.3, 60_001)
    col = response.columns(t)
    i, v = col["coil_current_A"], col["coil_voltage_V"]
    work = simpson(v * i, x=t)
    heat = R * simpson(i * i, x=t)
    stored = d.coil.stored_energy(i[-1]) - d.coil.stored_energy(i[0])
    co_energy = TURNS * simpson(d.coil.flux.flux(np.linspace(0, i[-1], 2001)),
                                x=np.linspace(0, i[-1], 2001))
    # 1e-6 relative: Simpson on 5 us samples of a solution right to 1e-9; the co-energy differs
    # from the stored energy by far more, so the balance tells them apart
    assert work == pytest.approx(heat + stored, rel=1e-6)
    assert abs(co_energy - stored) > 1e3 * 1e-6 * work


def test_pi_loop_is_first_order_with_its_design_bandwidth():
    """Kp = w L, Ki = w R: below the voltage limit I/I* = w / (s + w), so a step of the command
    rises as 1 - exp(-w t) (its -3 dB bandwidth is w)."""
    w, inductance, step = 2 * np.pi * 20, 0.5, 0.1
    d = drive(ConstantInductance(inductance, TURNS), bandwidth=w, max_voltage=100.0)
    command = CurrentVsTime((0.0, 0.01, 0.01 + 1e-7), (1.0, 1.0, 1.0 + step))
    response = d.response(command, STILL, 0.2, command_breaks(command, STILL, 0.2))
    t = np.linspace(0.0101, 0.2, 500)
    design = 1.0 + step * (1.0 - np.exp(-w * (t - 0.01 - 5e-8)))
    # 1e-7 A on the 0.1 A step: the 0.1 us command ramp is a step delayed by 0.05 us to O(w^2
    # 1e-14), the solver 1e-8 A; the voltage (Kp 0.1 A + R I < 20 V) stays below its limit
    assert np.abs(response(t, 0.0 * t) - design).max() < 1e-7
    assert response.columns(t)["coil_voltage_V"].max() < 100.0


def test_fluid_lag_is_first_order_behind_the_coil():
    tau = 2e-3
    d = drive(ConstantInductance(1e-4, TURNS), bandwidth=2 * np.pi * 5000, max_voltage=1e3,
              lag=FluidLag(tau))
    command = CurrentVsTime((0.0, 0.01, 0.01 + 1e-7), (1.0, 1.0, 2.0))
    response = d.response(command, STILL, 0.05, command_breaks(command, STILL, 0.05))
    # the coil follows within 1/w = 32 us, so one tau after the step the fluid's current has
    # gone 1 - 1/e of the way, give or take the coil's lag over tau (32 us / 2 ms = 1.6 %)
    share = float(response(0.01 + tau, 0.0)) - 1.0
    assert share == pytest.approx(1.0 - np.exp(-1.0), abs=0.02)


def test_copper_wire_resistance_and_its_temperature():
    wire = CopperWire(diameter=0.63e-3, turns=240, mean_turn_length=0.289)
    area = np.pi * 0.63e-3 ** 2 / 4
    assert wire.resistance == pytest.approx(1 / 58e6 * 240 * 0.289 / area, rel=1e-12)
    hot = CopperWire(0.63e-3, 240, 0.289, temperature=80.0)
    assert hot.resistance / wire.resistance == pytest.approx(1 + 0.00393 * 60, rel=1e-12)


# --------------------------------------------------------------------------- with the rotor

SCALE = 0.25  # the --quick run-up


def controlled_peaks(current):
    speed = example.speed_example(SCALE)
    system = RunUp(example.rotor_example(), (example.damper_example(),) * 2, speed, current)
    return peak(outputs(system, integrate(system, example.end_time_example(SCALE))))


def test_a_fast_coil_reproduces_the_ideal_peaks():
    command = example.current_cases()["controlled"]
    speed, t_end = example.speed_example(SCALE), example.end_time_example(SCALE)
    fast = drive(ConstantInductance(1e-4, TURNS), bandwidth=2 * np.pi * 5000, max_voltage=1e3)
    response = fast.response(command, speed, t_end, command_breaks(command, speed, t_end))
    ideal, rl = controlled_peaks(command), controlled_peaks(response)
    for key in ("peak_amplitude_m", "peak_transmitted_force_N"):
        assert rl[key] == pytest.approx(ideal[key], rel=1e-3)


class CurrentOfTheState:
    """A current profile that reads the coil's state of the joint integration."""

    value = 0.0

    def __call__(self, t, omega):
        return self.value + 0.0 * np.asarray(omega, dtype=float)


def test_pre_integrated_coil_equals_the_joint_integration():
    """Rotor and coil in one stiff integration against the coil first, then the rotor: the
    chain does not see the rotor, so both solve the same system (docs/theory.md §13)."""
    speed, t_end = ConstantSpeed(180.0), 0.03
    command = CurrentVsTime((0.0, 0.005, 0.006), (1.0, 1.0, 2.0))
    d = drive(ConstantInductance(0.05, TURNS), bandwidth=2 * np.pi * 50, max_voltage=24.0,
              lag=FluidLag(2e-3))
    rotor, damper = example.rotor_example(), example.damper_example()
    holder = CurrentOfTheState()
    joint_system = RunUp(rotor, (damper, damper), speed, holder)

    def joint(t, x):
        holder.value = float(d.fluid_current(x[8:]))
        command_now = float(command(t, 180.0))
        return np.concatenate([_generic_rhs(joint_system, t, x[:8]), d.rate(x[8:], command_now)])

    x0 = np.concatenate([np.zeros(8), d.steady_state(1.0)])
    times = np.linspace(0.0, t_end, 61)
    scale = np.concatenate([np.full(8, 1e-10), [1e-10, 4e-10, 4e-10, 1e-10]])
    together = solve_ivp(joint, (0.0, t_end), x0, method="Radau", t_eval=times, rtol=1e-9,
                         atol=scale, max_step=5e-4)
    assert together.success
    response = d.response(command, speed, t_end, command_breaks(command, speed, t_end))
    system = RunUp(rotor, (damper, damper), speed, response)
    apart = solve_ivp(lambda t, x: _generic_rhs(system, t, x), (0.0, t_end), np.zeros(8),
                      method="Radau", t_eval=times, rtol=1e-9, atol=scale[:8], max_step=5e-4)
    amplitude = np.abs(together.y[0]).max()
    # both to rtol 1e-9: agreement to 1e-6 of the orbit is the solvers', not the method's
    assert np.abs(apart.y[0] - together.y[0]).max() < 1e-6 * amplitude
    assert np.abs(response(times, times) - together.y[11]).max() < 1e-7


# --------------------------------------------------------------------------- command line


def test_simulate_rl_on_the_paper_rig_writes_the_coil_outputs(tmp_path):
    assert main(["simulate", "--quick", "-q", "--out", str(tmp_path), "--set",
                 "current.dynamics=rl", "--set", "current.cases=controlled", "--set",
                 "outputs.figures=false"]) == 0
    coil = read_csv(tmp_path / "coil_controlled.csv")
    assert {"commanded_current_A", "fluid_current_A", "coil_voltage_V"} <= set(coil)
    assert np.abs(coil["coil_voltage_V"]).max() == pytest.approx(24.0)  # voltage-limited rise
    switch = json.loads((tmp_path / "summary.json").read_text())["coil"]["controlled_switch"]
    # the 1.6 H coil on 24 V rises at most (24 - R I) / L = 12 A/s: 0.95 A takes > 50 ms
    assert switch["rise_delay_s"] > 0.03
    assert len(figure_coil({"controlled": coil}).axes) == 3


def test_a_supply_below_r_i_is_refused_before_anything_is_written(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["simulate", "--quick", "-q", "--out", str(out), "--set", "current.dynamics=rl",
                 "--set", "amplifier.max_voltage_V=5"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "amplifier.max_voltage_V" in err[0]
    assert not out.exists()


@pytest.mark.slow
def test_simulate_rl_on_the_realistic_rig(tmp_path):
    # the rig asks for nonlinear magnetics: simulate takes them from a calibration file
    rig = str(Path(__file__).resolve().parents[1] / "examples" / "realistic.toml")
    assert main(["calibrate", "--quick", "-q", "--config", rig, "--out",
                 str(tmp_path / "cal")]) == 0
    assert main(["simulate", "--quick", "-q", "--config", rig, "--out", str(tmp_path / "sim"),
                 "--calibration", str(tmp_path / "cal" / "calibration.json"),
                 "--set", "current.dynamics=rl"]) == 0
    assert "coil" in json.loads((tmp_path / "sim" / "summary.json").read_text())


def test_report_block_states_the_delay_and_the_peaks_side_by_side():
    from mrcal.report.coil_section import coil_blocks
    from mrcal.report.document import Table

    peaks = {"peak_amplitude_m": 2e-4, "peak_amplitude_speed_rad_per_s": 300.0,
             "peak_transmitted_force_N": 150.0, "peak_force_speed_rad_per_s": 320.0}
    summary = {"coil": {
        "drive": {"resistance_ohm": 3.84, "inductance_at_0A_H": 1.57,
                  "time_constant_at_0A_s": 0.41, "max_voltage_V": 24.0,
                  "fluid_response_time_s": 0.0},
        "controlled_switch": {"switched_share": 0.95, "rise_delay_s": 0.0554,
                              "rise_actual_speed_rad_per_s": 198.0, "fall_delay_s": 0.0091,
                              "peak_voltage_V": 24.0},
        "controlled_peaks": {"ideal": peaks, "rl": {**peaks, "peak_amplitude_m": 3e-4}}}}
    blocks = coil_blocks(summary)
    assert "55.4 ms after the command" in blocks[1].text
    table = [b for b in blocks if isinstance(b, Table)][0]
    assert table.rows[0][1:] == ("200", "300", "1.5000")
    assert coil_blocks({}) == []


def test_output_stage_makes_the_loop_second_order():
    """With the output stage w_a the open loop is w_c/s * w_a/(s + w_a): the closed loop
    w_c w_a / (s^2 + w_a s + w_c w_a), whose step response scipy.signal computes apart."""
    from scipy import signal

    w, wa, inductance, step = 2 * np.pi * 20, 2 * np.pi * 100, 0.5, 0.1
    coil = Coil(TURNS, R, ConstantInductance(inductance, TURNS))
    d = CoilDrive(coil, PIAmplifier.designed(coil, w, 100.0, output_bandwidth=wa))
    command = CurrentVsTime((0.0, 0.01, 0.01 + 1e-7), (1.0, 1.0, 1.0 + step))
    response = d.response(command, STILL, 0.15, command_breaks(command, STILL, 0.15))
    t = np.linspace(0.0, 0.14, 400)
    _, reference = signal.step(signal.lti([w * wa], [1.0, wa, w * wa]), T=t)
    # 1e-6 A on the 0.1 A step: the 0.1 us command ramp and scipy's matrix exponential
    assert np.abs(response(t + 0.01 + 5e-8, 0.0 * t) - (1.0 + step * reference)).max() < 1e-6


def test_the_default_rl_coil_is_the_laws_magnetic_circuit_and_its_copper():
    from mrcal.config.schema.coil import build_drive, mean_turn_length
    from mrcal.config.schema.dynamics import build_law
    from mrcal.config.study import Study

    study = Study.default().with_values({"current.dynamics": "rl"})
    coil = build_drive(study, build_law(study)).coil
    d, g = study.si("damper"), study.si("geometry")
    x1, x2 = d["X1"], d["X2"]
    # linear law: L = N 2 pi R L / (X1 + X2 c), the same at every current (PCHIP of a line)
    expected = g["turns"] * 2 * np.pi * d["radius"] * d["length"] / (x1 + x2 * d["clearance"])
    assert coil.inductance(np.array([0.0, 0.7, 2.0])) == pytest.approx(expected, rel=1e-12)
    wire = g["wire_diameter"]
    assert coil.resistance == pytest.approx(
        g["turns"] * mean_turn_length(g) / 58e6 / (np.pi * wire ** 2 / 4), rel=1e-12)
    assert build_drive(Study.default(), build_law(study)) is None  # 'ideal'


def test_a_law_flat_above_its_table_is_refused_for_the_rl_drive_naming_the_key():
    """A tabulated law is held constant above its top current; if its top rows saturate, PCHIP's
    end slope is 0 and B(c, I) is flat up to 1.5 x max_current: Psi(I) would not rise, and the
    refusal names coil.inductance_model (not the internal flux_table)."""
    from dynamics.film.law import TabulatedLaw
    from mrcal import ConfigError, Study
    from mrcal.config.schema.coil import build_drive

    films = (0.5e-3, 1.0e-3, 1.5e-3)
    currents = (0.5, 1.0, 2.0)
    # B saturates between 1 A and 2 A: it rises by 1e-4 T only, and PCHIP's end slope is 0
    induction = [[0.2, 0.15, 0.12], [0.4, 0.3, 0.25], [0.4001, 0.3001, 0.2501]]
    law = TabulatedLaw(films, currents, induction, linear_permeance=(0.5, 0.4, 0.33))
    study = Study.default().with_values({"current.dynamics": "rl"})
    with pytest.raises(ConfigError, match=r"^coil\.inductance_model: 'law' needs B\(c, I\)"):
        build_drive(study, law)
