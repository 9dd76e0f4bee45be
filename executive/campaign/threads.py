"""How many threads each campaign worker's libraries may start.

A trial's libraries start thread pools of their own when they load: Mesa's
llvmpipe (the CPU renderer) renders each frame on one thread per core, and
OpenBLAS (numpy's and scipy's), OpenMP and OpenCV size their pools to the cores
too. In a campaign with as many workers as cores, every worker's pools then
compete for the cores the other workers need (and OpenBLAS's and OpenCV's idle
threads may wait actively before they sleep). On the 2-core machine of
docs/speed.md, two workers ran the campaign benchmark's subset in 8 % less time on
average with one thread per library each, and warm trials in two processes
scaled 1.97-2.12x one instead of 1.76-1.78x (the fifth round there); the records
were the same bit for bit: a library's thread count changes how its work is
shared out, not what it computes (the replays and whole campaigns there).

So :func:`worker_environment` shares the cores out among the workers, the way
Ray sets ``OMP_NUM_THREADS`` for a task from its CPUs. A variable already set in
the environment is left as it is: the user's own setting wins.
"""

from __future__ import annotations

import os
from collections.abc import Iterator, Mapping
from contextlib import contextmanager

__all__ = (
    "THREAD_VARIABLES",
    "available_cores",
    "thread_settings",
    "worker_environment",
)

#: The environment variables the libraries read when they load, to size their
#: thread pools: OpenMP, OpenBLAS, MKL, OpenCV, Mesa's llvmpipe.
THREAD_VARIABLES = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "OPENCV_FOR_THREADS_NUM",
    "LP_NUM_THREADS",
)


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity where the OS has one)."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def thread_settings(
    workers: int, *, cores: int, environ: Mapping[str, str] | None = None
) -> dict[str, str]:
    """The thread variables to give each of ``workers`` workers on ``cores`` cores.

    Args:
        workers: worker processes running at once, >= 1.
        cores: the cores they share, >= 1.
        environ: the environment they start from (``os.environ`` if ``None``).

    Returns:
        ``{variable: count}`` for each variable of :data:`THREAD_VARIABLES` that
        ``environ`` does not set, the count ``max(1, cores // workers)``.
    """
    if workers < 1 or cores < 1:
        raise ValueError(f"workers and cores must be >= 1, got {workers}, {cores}")
    env = os.environ if environ is None else environ
    count = str(max(1, cores // workers))
    return {name: count for name in THREAD_VARIABLES if name not in env}


@contextmanager
def worker_environment(settings: Mapping[str, str]) -> Iterator[None]:
    """While active, processes started from here get ``settings`` in their environment.

    The variables are set in this process's environment, which a spawned process
    copies when it starts, and removed again on exit (only the ones this process
    did not have are set: :func:`thread_settings`). This process's own libraries
    read theirs when they loaded (Mesa's when the process first renders, which a
    campaign's own process does not do while its pool runs).
    """
    added = [name for name in settings if name not in os.environ]
    for name in added:
        os.environ[name] = settings[name]
    try:
        yield
    finally:
        for name in added:
            os.environ.pop(name, None)
