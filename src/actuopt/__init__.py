"""actuopt: choose the actuation of legged robots by trajectory optimization.

The public names load lazily, so that ``actuopt --help`` does not import CasADi.
"""

from actuopt.version import __version__

_PUBLIC = {
    "ActuoptError": "actuopt.errors", "ConfigError": "actuopt.errors",
    "Config": "actuopt.config", "load_config": "actuopt.config",
    "preset_names": "actuopt.config",
    "JumpProblem": "actuopt.problem", "solve": "actuopt.problem",
    "JumpResult": "actuopt.result",
    "SweepResult": "actuopt.sweep", "parse_range": "actuopt.sweep", "run_sweep": "actuopt.sweep",
}


def __getattr__(name):
    if name in _PUBLIC:
        import importlib

        return getattr(importlib.import_module(_PUBLIC[name]), name)
    raise AttributeError(f"module 'actuopt' has no attribute {name!r}")


__all__ = sorted(_PUBLIC) + ["__version__"]
