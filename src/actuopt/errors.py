"""Errors that the command line reports as one line with exit status 2."""


class ActuoptError(Exception):
    """A problem with the user's input, reported without a traceback."""


class ConfigError(ActuoptError, ValueError):
    """An invalid configuration, preset, key or value."""


def one_line(exc: BaseException) -> str:
    """An exception as one short line: its type and the first line of its message."""
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0][:200]}" if text else type(exc).__name__
