"""The exceptions of the rotorcouple module."""


class InputError(ValueError):
    """Bad input: a case, table or map that the program would reject with exit status 2.

    The message is the program's own (``file: location: got VALUE; expected WHAT``); the parts
    are attributes: ``file`` (the file read, "" for text in memory), ``location`` (a JSON
    pointer such as ``/rotors/0/radius_m``, or ``line L, column C``), ``value`` (what was
    found) and ``expected`` (what would have been accepted). They are empty where only the
    message is known (an error the program reported on its error stream).
    """

    def __init__(self, message, file="", location="", value="", expected=""):
        super().__init__(message)
        self.message = message
        self.file = file
        self.location = location
        self.value = value
        self.expected = expected


class RunError(RuntimeError):
    """A command that failed at run time (exit status 1 without an answer: a CFD that diverged,
    an external CFD program that failed, a file that could not be written). ``status`` is the
    program's exit status and ``log`` everything it wrote to its error stream."""

    def __init__(self, message, status=1, log=""):
        super().__init__(message)
        self.status = status
        self.log = log


def input_error(file, location, value, expected):
    """An InputError with the program's message form: ``file: location: got VALUE; expected
    WHAT`` (``<input>`` for text that is not from a file)."""
    message = file or "<input>"
    if location:
        message += ": " + location
    message += f": got {value}; expected {expected}"
    return InputError(message, file, location, value, expected)
