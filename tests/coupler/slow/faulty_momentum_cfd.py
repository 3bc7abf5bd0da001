#!/usr/bin/env python3
"""The template external CFD (examples/external-cfd/momentum_cfd.py) that fails in one chosen
cycle, for tests/coupler/slow/test_file_adapter_faults.cpp: a coupled run with it must stop
with the failure's own error and resume, with the plain template, from the last completed cycle.

usage: faulty_momentum_cfd.py MODE FAIL_CYCLE CYCLE_DIR/request.json

In every cycle other than FAIL_CYCLE it is the template. In FAIL_CYCLE:
  crash     a message on stderr, exit status 3
  abort     ended by SIGABRT
  hang      sleeps far longer than the case's timeout
  garbage   the template's answer, then result.json cut off in the middle
  nan       the template's answer with one value of the c_CFD map replaced by nan
  partial   the template's answer with the c_CFD map cut off after half its bytes
  missing   the template's maps, but no result.json (exit status 0)
"""

import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "examples", "external-cfd"))
import momentum_cfd as template  # noqa: E402


def airload_map_path(folder, request):
    return os.path.join(folder, request["rotors"][0]["result_files"]["airloads"])


def main(mode, fail_cycle, request_path):
    request = template.read_request(request_path)
    if request["cycle"] != fail_cycle:
        return template.main(["momentum_cfd.py", request_path])
    folder = os.path.dirname(os.path.abspath(request_path))
    if mode == "crash":
        sys.stderr.write("faulty_momentum_cfd: solver diverged at step 42\n")
        return 3
    if mode == "abort":
        sys.stderr.flush()
        os.abort()
    if mode == "hang":
        time.sleep(600)
        return 0
    status = template.main(["momentum_cfd.py", request_path])
    result = os.path.join(folder, "result.json")
    if mode == "garbage":
        with open(result, encoding="utf-8") as f:
            text = f.read()
        with open(result, "w", encoding="utf-8") as f:
            f.write(text[: len(text) // 2])
    elif mode == "nan":
        path = airload_map_path(folder, request)
        with open(path, encoding="utf-8") as f:
            lines = f.read().split("\n")
        row = next(i for i, line in enumerate(lines) if line and line[0].isdigit())
        fields = lines[row + 3].split(",")
        fields[2] = "nan"
        lines[row + 3] = ",".join(fields)
        with open(path, "w", encoding="utf-8") as f:
            f.write("\n".join(lines))
    elif mode == "partial":
        path = airload_map_path(folder, request)
        with open(path, encoding="utf-8") as f:
            text = f.read()
        with open(path, "w", encoding="utf-8") as f:
            f.write(text[: len(text) // 2])
    elif mode == "missing":
        os.remove(result)
    return status


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], int(sys.argv[2]), sys.argv[3]))
