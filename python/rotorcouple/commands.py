"""The program's commands from Python: the same code as `rotorcouple check|trim|cfd|run|sweep`,
run in this process, with their --json answers as dicts."""

import contextlib
import itertools
import json
import os
import re
from pathlib import Path

from . import _rotorcouple
from ._errors import InputError, RunError
from .case import Case, _write_atomically

_temporary_names = itertools.count()


def check(case):
    """`rotorcouple check`: the case validated, and its derived rotor data (solidity, tip Mach
    number, disk loading, Lock number ...) as a dict."""
    return _command("check", case, [], None)


def trim(case, fixed_controls=False, maps_dir=None, progress=None):
    """`rotorcouple trim`: the comprehensive model and the trim alone (no CFD). The dict has
    "converged", "rotors" (controls_deg, flap_deg, CT, CQ, CP, FM, thrust_N, torque_Nm,
    power_W per rotor) and "trim" (iterations, residuals). fixed_controls: evaluate the case's
    controls without its trim block. maps_dir: also write each rotor's airload and inflow maps
    on its exchange grid there (read them with rotorcouple.read_maps)."""
    options = []
    if fixed_controls:
        options.append("--fixed-controls")
    if maps_dir is not None:
        options += ["--maps", str(Path(maps_dir).absolute())]
    return _command("trim", case, options, progress)


def cfd(case, output_dir=None, vtk=None, progress=None):
    """`rotorcouple cfd`: the case's CFD alone with the initial trim's (or a prescribed) loads;
    the dict has CT, inflow_ratio_mean, steps and converged per rotor. output_dir: where the
    disk maps go; vtk: a VTK file of the flow field."""
    options = []
    if output_dir is not None:
        options += ["--output", str(Path(output_dir).absolute())]
    if vtk is not None:
        options += ["--vtk", str(Path(vtk).absolute())]
    return _command("cfd", case, options, progress)


def run(case, output_dir=None, resume=False, fixed_controls=False, progress=None):
    """`rotorcouple run`: the coupled delta-airload trim. Outputs (history.csv/json, maps/,
    restart/, plots) go to output_dir (default: the case's /output/dir). resume: continue from
    the last completed cycle of an earlier run of the same case. The dict has "converged",
    "cycles", "rotors" and "output_dir". progress(line) receives the cycle log as it is written;
    an exception raised there (KeyboardInterrupt too) stops the run at its next line, its last
    completed cycle kept for resume=True."""
    options = []
    if output_dir is not None:
        options += ["--output", str(Path(output_dir).absolute())]
    if resume:
        options.append("--resume")
    if fixed_controls:
        options.append("--fixed-controls")
    return _command("run", case, options, progress)


def sweep(case, values, command="trim", output_dir=None, jobs=None, progress=None):
    """`rotorcouple sweep`: the case over a grid of values of its keys. values maps a JSON
    pointer to (first, last, count) for count values evenly from first to last, or to one
    number: {"/trim/targets/0/value": (0.001, 0.008, 8)}. command: "trim" or "run". The dict
    has "points", one per grid point in grid order, each with "values", "converged", "failed",
    "message" and "rotors"; the folder (point-NNN/, sweep.csv, plots) is output_dir (default
    <the case's output folder's parent>/<name>-sweep). A second call resumes (docs/sweeps.md)."""
    options = []
    for pointer, spec in values.items():
        if isinstance(spec, (tuple, list)):
            if len(spec) != 3:
                raise InputError(f"sweep values: {pointer}: got {spec!r}; expected (first, last, "
                                 f"count) or one number", "", pointer, repr(spec),
                                 "(first, last, count) or one number")
            first, last, count = spec
            options += ["--set", f"{pointer}={first!r}:{last!r}:{int(count)}"]
        else:
            options += ["--set", f"{pointer}={spec!r}"]
    options += ["--command", command]
    if output_dir is not None:
        options += ["--output", str(Path(output_dir).absolute())]
    if jobs is not None:
        options += ["--jobs", str(int(jobs))]
    return _command("sweep", case, options, progress)


def _command(name, case, options, progress):
    with _case_file(case) as path:
        status, out, err = _rotorcouple.run_command([name, str(path), *options, "--json"],
                                                    progress)
    if status == 2:
        raise _error_from_log(name, err)
    try:
        answer = json.loads(out)
    except ValueError:
        answer = None
    if status == 0 and answer is not None:
        return answer
    if status == 1 and isinstance(answer, dict):
        return answer  # an answer that did not converge: "converged" is false
    lines = [l for l in err.splitlines() if l.strip()]
    raise RunError(f"rotorcouple {name} failed (exit status {status})"
                   + (f": {lines[-1]}" if lines else ""), status, err)


@contextlib.contextmanager
def _case_file(case):
    """A file holding the case: its own file if it is unchanged (or given as a path), else a
    hidden file next to it (so that its relative paths resolve as they do for the original),
    validated first so that errors name the case's own path, and removed afterwards."""
    if isinstance(case, (str, os.PathLike)):
        yield Path(case).absolute()
        return
    if not isinstance(case, Case):
        raise TypeError(f"expected a rotorcouple.Case or a path, got {type(case).__name__}")
    if case.unchanged():
        yield case.path
        return
    case.validate()
    path = case.path.parent / f".{case.path.stem}.python-{os.getpid()}-{next(_temporary_names)}.json"
    _write_atomically(path, case.text())
    try:
        yield path
    finally:
        with contextlib.suppress(FileNotFoundError):
            path.unlink()


_MESSAGE = re.compile(r"^(?P<file>.*?)(?:: (?P<location>/\S*|line \d+, column \d+))?: got "
                      r"(?P<value>.*); expected (?P<expected>.*)$", re.S)


def _error_from_log(name, err):
    """The InputError a command reported on its error stream ("rotorcouple NAME: error: ...")."""
    prefix = f"rotorcouple {name}: error: "
    lines = [l for l in err.splitlines() if l.startswith(prefix)]
    message = lines[-1][len(prefix):] if lines else err.strip()
    m = _MESSAGE.match(message)
    if not m:
        return InputError(message)
    return InputError(message, "" if m["file"] == "<input>" else m["file"], m["location"] or "",
                      m["value"], m["expected"])
