"""actuopt: choose the actuation of legged robots by trajectory optimization."""

__version__ = "0.1.0"

from actuopt.config import Config, load_config, preset_names  # noqa: E402
from actuopt.errors import ActuoptError, ConfigError  # noqa: E402
from actuopt.solve import JumpResult, solve  # noqa: E402
from actuopt.sweep import SweepResult, parse_range, run_sweep  # noqa: E402


def sweep(config: Config, hip, knee=None, progress=None):
    """Sweep gear ratios; ``hip``/``knee`` are arrays or ``"START:STOP:STEP"`` strings.

    Returns a pandas DataFrame with the columns of ``results.csv``; use
    :func:`run_sweep` to keep every design's full solution as well.
    """
    hips = parse_range(hip, "hip range") if isinstance(hip, str) else hip
    knees = parse_range(knee, "knee range") if isinstance(knee, str) else knee
    return run_sweep(config, hips, knees, progress).table


__all__ = ["ActuoptError", "Config", "ConfigError", "JumpResult", "SweepResult",
           "__version__", "load_config", "parse_range", "preset_names", "run_sweep",
           "solve", "sweep"]
