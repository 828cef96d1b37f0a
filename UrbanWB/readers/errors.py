class InputError(Exception):
    """A whole-file problem: missing, unknown format, unparsable, empty. One line for the user."""
