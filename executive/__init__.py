"""Task trees from YAML, the tick loop in sim time, results, logs, campaigns, CLI."""

from common.version import __version__
from executive.errors import ExecutiveError

__all__ = ("ExecutiveError", "__version__")
