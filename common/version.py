"""The one version string of the ``lucy`` distribution, and the source it runs from."""

from __future__ import annotations

import functools
import subprocess

__all__ = ("__version__", "source_commit")

__version__ = "0.1.0"


@functools.cache
def source_commit() -> str:
    """The git commit of the checkout Lucy runs from, for records and reports.

    Returns:
        The commit hash, with ``+dirty`` when tracked files differ from it, or
        ``unknown`` outside a git checkout (an installed wheel) or without git.
    """
    from common.paths import REPO_ROOT

    def git(*args: str) -> str:
        done = subprocess.run(
            ["git", *args],
            cwd=REPO_ROOT,
            capture_output=True,
            text=True,
            check=True,
            timeout=10,
        )
        return done.stdout.strip()

    try:
        commit = git("rev-parse", "HEAD")
        dirty = bool(git("status", "--porcelain", "--untracked-files=no"))
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return f"{commit}+dirty" if dirty else commit
