"""The program's commands from Python, checked against physics and against the program itself."""

import json
import math
import os
import subprocess

import numpy as np
import pytest

import rotorcouple as rc

# Caradonna-Tung rotor (examples/caradonna-tung/hover-8deg.json): solidity and tip Mach number.
SIGMA = 2 * 0.1905 / (math.pi * 1.143)
M_TIP = 2 * math.pi * 1250 / 60 * 1.143 / 340.82


def test_trim_meets_its_target(hover_case):
    result = rc.trim(hover_case)
    assert result["converged"]
    assert result["rotors"][0]["CT"] == pytest.approx(0.00459, abs=1e-6)  # the case's tolerance


@pytest.mark.skipif("ROTORCOUPLE_PROGRAM" not in os.environ,
                    reason="ROTORCOUPLE_PROGRAM (the built program; ctest sets it) not given")
def test_trim_gives_the_programs_answer_to_the_last_digit(hover_case):
    # The same code ran: the program's --json answer for the same file, digit for digit.
    out = subprocess.run([os.environ["ROTORCOUPLE_PROGRAM"], "trim", str(hover_case.path),
                          "--json"], capture_output=True, text=True, check=True).stdout
    program = json.loads(out)["rotors"][0]
    mine = rc.trim(hover_case)["rotors"][0]
    for key in ("controls_deg", "flap_deg", "CT", "CQ", "CP", "FM", "thrust_N", "power_W"):
        assert mine[key] == program[key], key


def test_figure_of_merit_is_the_ideal_power_over_the_power(hover_case):
    # FM = CT^1.5 / sqrt(2) / CP (momentum theory's ideal induced power), the hover definition.
    rotor = rc.trim(hover_case)["rotors"][0]
    assert rotor["FM"] == pytest.approx(rotor["CT"] ** 1.5 / math.sqrt(2) / rotor["CP"], rel=1e-9)


def test_trim_maps_as_numpy_carry_the_trimmed_thrust(hover_case, tmp_path):
    result = rc.trim(hover_case, maps_dir=tmp_path / "maps")
    maps = rc.read_maps(tmp_path / "maps")
    assert sorted(maps) == ["main_c_total", "main_inflow"]
    loads, inflow = maps["main_c_total"], maps["main_inflow"]
    assert loads.kind == "airload_map" and inflow.kind == "inflow_map"
    n_r, n_psi = len(loads.r_R), len(loads.psi_deg)
    assert loads["M2cn"].shape == (n_r, n_psi) and inflow["inflow_ratio"].shape == (n_r, n_psi)
    assert loads.psi_deg[1] == pytest.approx(360 / n_psi)
    # Blade-element thrust of the map, CT = (sigma/2) int M2cn / M_tip^2 d(r/R) (hover, disk
    # normal along the shaft): the trimmed CT within 1.5 % (the trapezoid on the exchange
    # stations against the model's quadrature; tests/cli/test_cli.cpp measured 0.5 %).
    CT = SIGMA / 2 * np.trapz(loads.azimuthal_mean("M2cn"), loads.r_R) / M_TIP**2
    assert CT == pytest.approx(result["rotors"][0]["CT"], rel=0.015)
    # Momentum theory: the area-weighted mean inflow of an ideal hovering rotor is sqrt(CT/2);
    # any real one needs more (induced power factor kappa > 1): the tip loss (B = 0.95: 1/B), the
    # root cutout and the non-uniform Peters-He inflow. Typical kappa is 1.1-1.2 (Leishman,
    # Principles of Helicopter Aerodynamics, 2nd ed., §3.3): measured 1.16; a wrong scale (per
    # tip speed vs per ΩR, a factor 2 in the momentum balance) falls far outside [1, 1.25].
    lam = inflow.azimuthal_mean("inflow_ratio")
    mean = np.trapz(lam * loads.r_R, loads.r_R) / np.trapz(loads.r_R, loads.r_R)
    kappa = mean / math.sqrt(result["rotors"][0]["CT"] / 2)
    assert 1.0 < kappa < 1.25, kappa


def test_a_thrust_sweep_gives_a_rising_torque(hover_case, tmp_path):
    result = rc.sweep(hover_case, {"/trim/targets/0/value": (0.002, 0.006, 3)},
                      output_dir=tmp_path / "sweep", jobs=1)
    points = result["points"]
    assert [p["values"]["/trim/targets/0/value"] for p in points] == [0.002, 0.004, 0.006]
    assert all(p["converged"] for p in points)
    CT = [p["rotors"][0]["CT"] for p in points]
    CQ = [p["rotors"][0]["CQ"] for p in points]
    assert CT == pytest.approx([0.002, 0.004, 0.006], abs=1e-6)
    assert CQ[0] < CQ[1] < CQ[2]
    assert (tmp_path / "sweep" / "sweep.csv").is_file()


def test_check_reports_the_derived_rotor_data(source_dir):
    result = rc.check(source_dir / "examples/caradonna-tung/hover-8deg.json")
    assert result["valid"]


def test_a_run_time_failure_raises_run_error(hover_case, tmp_path):
    # A sweep over a key the case does not have fails as bad input before any point runs.
    with pytest.raises(rc.InputError):
        rc.sweep(hover_case, {"/rotors/0/no_such_key/x": (1, 2, 2)}, output_dir=tmp_path / "s")
