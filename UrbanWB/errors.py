"""The error a whole run ends with: shown to the user as one `error:` line."""


class UrbanError(Exception):
    """A whole-run problem (missing file, unknown format, bad option), shown as one line."""
