"""One campaign at a time per output directory: an advisory file lock.

Two ``lucy campaign`` runs into the same ``--out`` would both run every trial and
write each line twice. :class:`CampaignLock` takes an exclusive ``flock`` on
``DIR/.campaign.lock`` for the whole run and writes who holds it there; a second
run fails at once with the holder's pid, host, start time and command. The lock
is the operating system's: it goes away with the process that held it, so a
killed campaign leaves nothing stale behind.
"""

from __future__ import annotations

import datetime
import fcntl
import json
import os
import socket
import sys
from pathlib import Path
from types import TracebackType
from typing import IO

from common import InputError

__all__ = ("LOCK_FILE", "CampaignLock")

#: The lock file inside a campaign's output directory.
LOCK_FILE = ".campaign.lock"


class CampaignLock:
    """Hold ``DIR/.campaign.lock`` while a campaign writes into ``DIR``.

    Args:
        out_dir: the campaign's output directory (created if missing).

    Raises:
        InputError: on entering, when another process holds the lock.
    """

    def __init__(self, out_dir: str | Path) -> None:
        self.path = Path(out_dir) / LOCK_FILE
        self._stream: IO[str] | None = None

    def __enter__(self) -> CampaignLock:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        stream = self.path.open("a+", encoding="utf-8")
        try:
            fcntl.flock(stream.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            stream.seek(0)
            holder = stream.read().strip() or "unknown"
            stream.close()
            raise InputError(
                f"{self.path.parent} is in use by another campaign ({holder})",
                source=self.path,
                fix="Wait for it to finish, or give another --out",
            ) from None
        stream.seek(0)
        stream.truncate()
        stream.write(
            json.dumps(
                {
                    "pid": os.getpid(),
                    "host": socket.gethostname(),
                    "started": datetime.datetime.now(datetime.UTC).isoformat(
                        timespec="seconds"
                    ),
                    "command": " ".join(sys.argv),
                }
            )
        )
        stream.flush()
        self._stream = stream
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        traceback: TracebackType | None,
    ) -> None:
        if self._stream is not None:
            fcntl.flock(self._stream.fileno(), fcntl.LOCK_UN)
            self._stream.close()
            self._stream = None
