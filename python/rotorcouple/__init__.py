"""rotorcouple from Python: cases, the program's commands, and disk maps as numpy arrays.

    import rotorcouple as rc
    case = rc.load_case("examples/caradonna-tung/hover-8deg.json")
    case.set("/trim/targets/0/value", 0.005)
    result = rc.trim(case, maps_dir="out/maps")        # dict, as `rotorcouple trim --json`
    loads = rc.read_map("out/maps/main_c_total.csv")   # DiskMap: r_R, psi_deg, loads["M2cn"]

Commands (check, trim, cfd, run, sweep) run the same code as the program, in this process; they
return its --json answer as a dict, raise InputError for bad input (with the program's message:
file, JSON pointer or line, value, expectation) and RunError for a run-time failure. An answer
that did not converge is returned, with "converged": false. docs/python.md.
"""

from ._errors import InputError, RunError
from ._rotorcouple import __version__
from .case import Case, load_case
from .commands import cfd, check, run, sweep, trim
from .maps import DiskMap, read_map, read_maps

__all__ = ["Case", "DiskMap", "InputError", "RunError", "__version__", "cfd", "check",
           "load_case", "read_map", "read_maps", "run", "sweep", "trim"]
