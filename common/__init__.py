"""Shared plumbing below every other package: input errors, YAML specs, paths.

Nothing here knows about robots, primitives or trees; ``primitives``, ``world``,
``skills`` and ``executive`` may all import it.
"""

from common.errors import ConfigError, InputError, UnknownNameError
from common.paths import REPO_ROOT, configs_dir
from common.version import __version__
from common.yaml_spec import SPEC_CONFIG, line_of, load_yaml, parse_spec

__all__ = (
    "REPO_ROOT",
    "SPEC_CONFIG",
    "ConfigError",
    "InputError",
    "UnknownNameError",
    "__version__",
    "configs_dir",
    "line_of",
    "load_yaml",
    "parse_spec",
)
