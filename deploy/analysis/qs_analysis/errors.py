"""The one error the commands raise for input they cannot use."""


class InputError(Exception):
    """A missing or malformed input file, or an argument no file can satisfy. The message names
    the file (and the line where there is one); the entry point prints it after the command's
    name and exits 1, so that a user sees what to fix instead of a traceback."""
