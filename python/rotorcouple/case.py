"""Case files as Python objects: read, change, validate and write back."""

import copy
import json
import os
import tempfile
from pathlib import Path

from . import _rotorcouple
from ._errors import input_error


class Case:
    """A rotorcouple case: its JSON as nested dicts and lists (``data``) and the file it came
    from (``path``), whose folder is where its relative paths (airfoil tables, output folder,
    external-CFD scripts) resolve.

    ``case["trim"]["targets"][0]["value"] = 0.005`` or ``case.set("/trim/targets/0/value",
    0.005)`` changes it; ``validate()`` checks it as the program would; the commands
    (``rotorcouple.trim(case)`` ...) run it as it is now.
    """

    def __init__(self, data, path):
        self.data = data
        self.path = Path(path).absolute()
        self._file_data = None  # the data as read from path, if it was

    @property
    def name(self):
        return self.data.get("name", self.path.stem)

    def __getitem__(self, key):
        return self.data[key]

    def __setitem__(self, key, value):
        self.data[key] = value

    def __contains__(self, key):
        return key in self.data

    def __repr__(self):
        return f"rotorcouple.Case({self.name!r}, path={str(self.path)!r})"

    def copy(self):
        """A deep copy that resolves its relative paths against the same folder."""
        other = Case(copy.deepcopy(self.data), self.path)
        other._file_data = self._file_data
        return other

    def get(self, pointer):
        """The value at a JSON pointer (RFC 6901), e.g. ``case.get("/rotors/0/radius_m")``."""
        parent, key = _walk(self.data, pointer, str(self.path))
        try:
            return parent[key]
        except (KeyError, IndexError):
            raise input_error(str(self.path), pointer, "nothing", "a key of the case") from None

    def set(self, pointer, value):
        """Sets the value at a JSON pointer; the last key may be new, its parents must exist.
        Returns the case, so that calls chain."""
        parent, key = _walk(self.data, pointer, str(self.path))
        if isinstance(parent, list) and not 0 <= key < len(parent):
            raise input_error(str(self.path), pointer, f"index {key}", f"an index below {len(parent)}")
        parent[key] = value
        return self

    def text(self):
        """The case as JSON text, as write() writes it."""
        return json.dumps(self.data, indent=2) + "\n"

    def validate(self):
        """Checks the case as the program's loader does (every key, range and referenced table).
        Raises rotorcouple.InputError naming the key (JSON pointer), the value and what was
        expected; errors name this case's path."""
        _rotorcouple.validate_case(self.text(), str(self.path))
        return self

    def write(self, path=None):
        """Writes the case as JSON to path (default: its own path), atomically: a temporary file
        in the same folder renamed over the target, so that a reader never sees half a file.
        Relative paths inside the case are written as they are: write next to the original, or
        make them absolute first. Returns the path written."""
        target = Path(path).absolute() if path is not None else self.path
        _write_atomically(target, self.text())
        if path is None or target == self.path:
            self._file_data = copy.deepcopy(self.data)
        return target

    def unchanged(self):
        """True if the case is what its file holds (the commands then run the file itself)."""
        return self._file_data is not None and self._file_data == self.data and self.path.is_file()


def load_case(path):
    """Reads and validates a case file: a rotorcouple.Case, or rotorcouple.InputError (JSON
    syntax errors with line and column, bad keys with their JSON pointer)."""
    path = Path(path).absolute()
    try:
        text = path.read_text()
    except OSError as e:
        raise input_error(str(path), "", f"a file that cannot be read ({e.strerror})", "a case file") from None
    _rotorcouple.validate_case(text, str(path))  # also reports JSON syntax errors by line
    case = Case(json.loads(text), path)
    case._file_data = copy.deepcopy(case.data)
    return case


def _walk(data, pointer, file=""):
    """(container, key) for the last token of a JSON pointer; the containers before it must
    exist."""
    if pointer == "" or not pointer.startswith("/"):
        raise input_error(file, "", f"pointer {pointer!r}", "a JSON pointer such as /rotors/0/rpm")
    tokens = [t.replace("~1", "/").replace("~0", "~") for t in pointer[1:].split("/")]
    node = data
    for depth, token in enumerate(tokens):
        if isinstance(node, list):
            if not token.isdigit():
                where = "/" + "/".join(tokens[:depth + 1])
                raise input_error(file, where, repr(token), "an array index")
            token = int(token)
        elif not isinstance(node, dict):
            where = "/" + "/".join(tokens[:depth])
            raise input_error(file, where, "a value", f"an object or an array to hold {pointer}")
        if depth == len(tokens) - 1:
            return node, token
        try:
            node = node[token]
        except (KeyError, IndexError):
            where = "/" + "/".join(tokens[:depth + 1])
            raise input_error(file, where, "nothing", f"an existing key on the way to {pointer}") from None
    raise AssertionError("unreachable")


def _write_atomically(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
