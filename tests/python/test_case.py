"""Cases from Python: loading, JSON-pointer edits, validation with the program's messages, and
writing back."""

import json

import pytest

import rotorcouple as rc


def test_load_case_reads_the_example(source_dir):
    case = rc.load_case(source_dir / "examples/caradonna-tung/hover-8deg.json")
    assert case.name == "caradonna-tung-8deg"
    assert case.get("/rotors/0/radius_m") == 1.143
    assert case["rotors"][0]["blades"] == 2
    assert case.unchanged()


def test_a_bad_value_raises_input_error_with_the_pointer(hover_case):
    hover_case.set("/rotors/0/radius_m", -1.0)
    assert not hover_case.unchanged()
    with pytest.raises(rc.InputError) as e:
        hover_case.validate()
    # The same parts as the program's message: file, JSON pointer, value, expectation.
    assert e.value.file == str(hover_case.path)
    assert e.value.location == "/rotors/0/radius_m"
    assert e.value.value == "-1.0"  # as the JSON text has it
    assert "> 0" in e.value.expected
    assert str(e.value).startswith(f"{hover_case.path}: /rotors/0/radius_m: got -1.0; expected")
    # A command on the changed case reports it the same way, naming the case's own file.
    with pytest.raises(rc.InputError) as e:
        rc.trim(hover_case)
    assert e.value.location == "/rotors/0/radius_m"
    assert e.value.file == str(hover_case.path)


def test_a_json_syntax_error_names_the_line(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{\n  "name": "x",\n  "rotors": [1, 2,,]\n}\n')
    with pytest.raises(rc.InputError) as e:
        rc.load_case(path)
    assert e.value.location.startswith("line 3, column")


def test_an_unknown_key_is_an_error(hover_case):
    hover_case["rotors"][0]["radius_ft"] = 3.75
    with pytest.raises(rc.InputError) as e:
        hover_case.validate()
    assert "radius_ft" in e.value.location


def test_pointers_that_lead_nowhere_are_errors(hover_case):
    with pytest.raises(rc.InputError) as e:
        hover_case.set("/rotors/3", {})
    assert e.value.value == "index 3" and e.value.expected == "an index below 1"
    with pytest.raises(rc.InputError) as e:
        hover_case.set("/rotors/3/rpm", 1000)
    assert e.value.location == "/rotors/3"
    with pytest.raises(rc.InputError):
        hover_case.set("/nosuch/key", 1)
    with pytest.raises(rc.InputError):
        hover_case.set("rotors", 1)  # not a pointer
    with pytest.raises(rc.InputError):
        hover_case.get("/rotors/0/nosuch")
    # "~1" is "/" and "~0" is "~" in a token (RFC 6901).
    hover_case.set("/description", "a")
    assert hover_case.get("/description") == "a"


def test_write_round_trips_and_leaves_no_temporary_file(hover_case, tmp_path):
    hover_case.set("/trim/targets/0/value", 0.005)
    target = tmp_path / "sub" / "changed.json"
    assert hover_case.write(target) == target
    assert sorted(p.name for p in target.parent.iterdir()) == ["changed.json"]
    again = rc.load_case(target)
    assert again.data == hover_case.data
    assert json.loads(target.read_text())["trim"]["targets"][0]["value"] == 0.005


def test_a_changed_case_runs_from_a_hidden_file_that_is_removed(hover_case):
    before = sorted(p.name for p in hover_case.path.parent.iterdir())
    hover_case.set("/trim/targets/0/value", 0.005)
    rc.trim(hover_case)
    assert sorted(p.name for p in hover_case.path.parent.iterdir()) == before


def test_copy_is_deep(hover_case):
    other = hover_case.copy()
    other.set("/rotors/0/rpm", 1000)
    assert hover_case.get("/rotors/0/rpm") == 1250
