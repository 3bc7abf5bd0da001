"""The coupled run from Python: its progress log, its answer, an interruption from the progress
callback, and the resume that continues it to the same answer as an uninterrupted run."""

import os
import signal

import pytest

import rotorcouple as rc


def test_run_reports_progress_and_stops_at_its_cycle_limit(tiny_coupled_case, tmp_path):
    lines = []
    result = rc.run(tiny_coupled_case, output_dir=tmp_path / "run", progress=lines.append)
    assert result["converged"] is False  # two cycles by construction
    assert result["cycles"] == 2 and len(result["history"]) == 2
    assert any("cycle 1" in line for line in lines), lines
    assert any("not converged" in line for line in lines), lines
    assert (tmp_path / "run" / "history.csv").is_file()


class Stop(Exception):
    pass


def test_an_exception_in_progress_stops_the_run_and_resume_finishes_it(tiny_coupled_case,
                                                                       tmp_path):
    reference = rc.run(tiny_coupled_case, output_dir=tmp_path / "reference")

    def stop_after_cycle_0(line):
        # The cycle table's first row is written once cycle 0 (the trim with the lifting line's
        # own inflow and the first CFD) is complete and its restart saved.
        if line.lstrip().startswith("0 "):
            raise Stop(line)

    with pytest.raises(Stop):
        rc.run(tiny_coupled_case, output_dir=tmp_path / "run", progress=stop_after_cycle_0)
    assert (tmp_path / "run" / "restart" / "state.json").is_file()
    resumed = rc.run(tiny_coupled_case, output_dir=tmp_path / "run", resume=True)
    assert resumed["resumed"] is True
    # The same cycles as the uninterrupted run: controls, loads and residuals to the last digit
    # (the restart stores the full state); only the wall times differ, and the CFD's message,
    # which says that the resumed cycle started from the stored flow field.
    assert len(resumed["history"]) == len(reference["history"]) == 2
    for mine, theirs in zip(resumed["history"], reference["history"]):
        assert without_times(mine) == without_times(theirs)


def without_times(record):
    if isinstance(record, dict):
        return {k: without_times(v) for k, v in record.items()
                if not k.endswith("_s") and k != "message"}
    if isinstance(record, list):
        return [without_times(v) for v in record]
    return record


def test_ctrl_c_stops_a_run(tiny_coupled_case, tmp_path):
    # SIGINT while the run is in C++ (the GIL released) is seen at its next log line.
    def interrupt(line):
        os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        rc.run(tiny_coupled_case, output_dir=tmp_path / "run", progress=interrupt)
