"""Exceptions the friendly layer raises. Their ``str`` is the one-line message a user sees."""
from __future__ import annotations


class SqueaklabError(Exception):
    """Base class: anything the user can fix by changing input."""


class ConfigError(SqueaklabError, ValueError):
    """A config field has a value that is not allowed."""

    def __init__(self, field: str, value, allowed: str):
        self.field, self.value, self.allowed = field, value, allowed
        super().__init__(f"{field} = {value!r}: {allowed}")


class GaitFileError(SqueaklabError, ValueError):
    """A gait CSV file that cannot be used as it is."""


class OutputError(SqueaklabError, OSError):
    """An output that cannot be written (exists, or the directory is not writable)."""


class ResultFileError(SqueaklabError, ValueError):
    """A file that is not a readable squeaklab result."""


class IntegrationError(SqueaklabError, RuntimeError):
    """The integration stopped early; ``result`` holds what was computed until then."""

    def __init__(self, message: str, result):
        self.result = result
        super().__init__(message)
