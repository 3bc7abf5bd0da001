"""Disk maps (docs/maps.md) as numpy arrays."""

import json
from pathlib import Path

import numpy as np

from . import _rotorcouple
from ._errors import input_error


class DiskMap:
    """Quantities on an (r, ψ) grid of one rotor's disk.

    ``r_R`` (n_r,) radial stations r/R; ``psi_deg`` (n_psi,) azimuths 360 k / n_psi, ψ = 0 aft
    and growing in the direction of rotation; ``fields`` maps a field name to an (n_r, n_psi)
    array: M2cn, M2cc, M2cm (M² times the section normal force, chord force and quarter-chord
    moment coefficients) for an airload map, inflow_ratio (λ, positive down through the disk)
    for an inflow map. ``map["M2cn"]`` is ``map.fields["M2cn"]``.
    """

    def __init__(self, kind, rotor, r_R, n_psi, fields, path=None):
        self.kind = kind
        self.rotor = rotor
        self.r_R = np.asarray(r_R, dtype=float)
        self.psi_deg = 360.0 * np.arange(int(n_psi)) / int(n_psi)
        self.fields = {k: np.asarray(v, dtype=float) for k, v in fields.items()}
        self.path = path

    def __getitem__(self, field):
        return self.fields[field]

    def __repr__(self):
        return (f"rotorcouple.DiskMap({self.kind}, rotor {self.rotor!r}, {len(self.r_R)} x "
                f"{len(self.psi_deg)}, fields {sorted(self.fields)})")

    def azimuthal_mean(self, field):
        """The ψ-mean of a field at each radial station, (n_r,)."""
        return self.fields[field].mean(axis=1)


def read_map(path):
    """A disk map file (CSV or JSON, airload or inflow map) as a DiskMap; the program's reader
    checks it (rotorcouple.InputError naming the file and line for a bad one)."""
    path = Path(path).absolute()
    kind = _kind(path)
    reader = _rotorcouple.read_airload_map if kind == "airload_map" else _rotorcouple.read_inflow_map
    d = reader(str(path))
    return DiskMap(d["kind"], d["rotor"], d["r_R"], d["n_psi"], d["fields"], path)


def read_maps(directory):
    """Every disk map in a folder (a run's maps/, trim(maps_dir=...)) by file stem:
    {"main_c_total": DiskMap, "main_inflow": DiskMap, ...}. Files that are not disk maps are
    left out."""
    directory = Path(directory)
    maps = {}
    for path in sorted(directory.iterdir()):
        if path.suffix in (".csv", ".json") and path.is_file():
            try:
                _kind(path)
            except ValueError:
                continue
            maps[path.stem] = read_map(path)
    return maps


def _kind(path):
    """airload_map or inflow_map, from the file's header; ValueError (an InputError) otherwise."""
    kind = None
    try:
        if path.suffix == ".json":
            with open(path) as f:
                kind = json.load(f).get("kind")
        else:
            with open(path) as f:
                for line in f:
                    if not line.startswith("#"):
                        break
                    if line.startswith("# kind:"):
                        kind = line.split(":", 1)[1].strip()
    except (OSError, ValueError, AttributeError) as e:
        raise input_error(str(path), "", f"a file that cannot be read as a disk map ({e})",
                          "a disk map file (docs/maps.md)") from None
    if kind not in ("airload_map", "inflow_map"):
        raise input_error(str(path), "kind", repr(kind), "airload_map or inflow_map")
    return kind
