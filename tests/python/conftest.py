"""Fixtures of the Python module's tests (run by ctest: tests/CMakeLists.txt sets PYTHONPATH to
the build tree's package and ROTORCOUPLE_SOURCE_DIR to the source tree)."""

import json
import os
from pathlib import Path

import pytest

import rotorcouple as rc

SOURCE_DIR = Path(os.environ.get("ROTORCOUPLE_SOURCE_DIR", Path(__file__).parents[2]))


@pytest.fixture
def source_dir():
    return SOURCE_DIR


def example_copy(tmp_path, relative="examples/caradonna-tung/hover-8deg.json", change=None):
    """An example case copied into tmp_path with its airfoil tables made absolute and its output
    folder inside tmp_path, so that a test writes nothing into the source tree."""
    data = json.loads((SOURCE_DIR / relative).read_text())
    source = (SOURCE_DIR / relative).parent
    for rotor in data["rotors"]:
        rotor["airfoils"] = {k: str((source / v).resolve()) for k, v in rotor["airfoils"].items()}
    data["output"] = {"dir": str(tmp_path / "out")}
    if change:
        change(data)
    path = tmp_path / Path(relative).name
    path.write_text(json.dumps(data, indent=2))
    return rc.load_case(path)


@pytest.fixture
def hover_case(tmp_path):
    """The Caradonna-Tung 8 deg hover case (lifting line, trimmed to CT 0.00459)."""
    return example_copy(tmp_path)


def tiny_coupled(data):
    """The Caradonna-Tung case with a 6 cells/R lattice in a 3 x 3 x 4 R box, 300 steps per
    cycle and two cycles: seconds, and stopped by its cycle limit (tests/cli/test_cli_run.cpp
    uses the same)."""
    data["comprehensive"]["azimuth_steps"] = 24
    data["comprehensive"]["radial_elements"] = 12
    data["cfd"] = {"solver": "lbm", "lbm": {"cells_per_radius": 6, "domain_R": [3.0, 3.0, 4.0],
                                            "max_steps": 300, "steady_tolerance": 1e-4}}
    data["coupling"] = {"max_cycles": 2,
                        "acceleration": {"method": "constant", "relaxation": 1.0}}


@pytest.fixture
def tiny_coupled_case(tmp_path):
    return example_copy(tmp_path, change=tiny_coupled)
