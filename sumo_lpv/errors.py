"""The package's errors: every failure a user can cause or meet derives from ``SumoLpvError``.

Each message is one line naming the file, key or option and what was expected; the CLI
prints it and exits with code 2, without a traceback. Errors about values derive from
``ValueError`` as well, so callers that caught ``ValueError`` keep working.
"""

from __future__ import annotations


class SumoLpvError(Exception):
    """An expected failure; the message is one line."""


class UsageError(SumoLpvError):
    """A command-line option or argument that cannot be used."""


class ConfigError(SumoLpvError, ValueError):
    """A scenario or study file, or an option, that cannot be used."""


class NetworkError(SumoLpvError, ValueError):
    """A network file that cannot be read."""


class RouteError(SumoLpvError, ValueError):
    """A route that does not fit the network."""


class SumocfgError(SumoLpvError, ValueError):
    """A .sumocfg that cannot be used."""


class DataFileError(SumoLpvError, ValueError):
    """A results.csv or trajectory.csv that cannot be read as one."""


class RunFolderError(SumoLpvError):
    """An output folder that cannot be used (a file, not writable, or holding a run)."""


class SimulationError(SumoLpvError):
    """SUMO (or one of its tools) refused to start or failed during the run."""


class SchedulerError(SumoLpvError):
    """A Dask scheduler address that is malformed or cannot be reached."""


def one_line(exc: BaseException, limit: int = 300) -> str:
    """The exception's message as one line of at most ``limit`` characters."""
    lines = [line.strip() for line in str(exc).splitlines() if line.strip()]
    text = " ".join(lines) if lines else type(exc).__name__
    return text if len(text) <= limit else text[: limit - 3] + "..."
