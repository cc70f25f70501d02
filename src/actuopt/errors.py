"""Errors that the command line reports as one line with exit status 2."""


class ActuoptError(Exception):
    """A problem with the user's input, reported without a traceback."""


class ConfigError(ActuoptError, ValueError):
    """An invalid configuration, preset, key or value."""
