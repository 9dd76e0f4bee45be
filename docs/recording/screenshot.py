"""Screenshot a failed trial's Rerun recording in the web viewer (headless Chromium).

Runs one trial with a recording (default: the grasp task on the dining table with the
noodle box, seed 0, which ends in a collision: the safety stop), serves Rerun's web
viewer (``rr.serve_web_viewer``) and the ``.rrd`` (over HTTP, from this process),
opens the recording in headless Chromium, waits in real time until the viewer has
loaded all of it, moves the viewer's time cursor to the failure (paused) through the
viewer's own control API, lets it draw, and saves a PNG through Chromium's DevTools
protocol::

    .venv/bin/python docs/recording/screenshot.py  # docs/recording/collision.png
    .venv/bin/python docs/recording/screenshot.py --seed 1 --out /tmp/success.png

Needs ``chromium`` on the PATH (``apt-get install -y chromium``). Not part of
``make test``; ``tests/executive/test_world_recording.py`` runs it once in the slow
set. The viewer draws WebGL in a software rasterizer here, so a picture takes about
a minute.

The viewer is driven with ``WebHandle.viewer_control``, which takes an encoded
``rerun.viewer_control.v1alpha1.ViewerControlRequest`` (field numbers of Rerun 0.46,
the version ``constraints.txt`` pins), and ``WebHandle.viewer_state`` (a
``GetStateResponse``); the few fields used are encoded by hand below.
"""

from __future__ import annotations

import argparse
import base64
import functools
import http.server
import json
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse
import urllib.request
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
if str(REPO_ROOT) not in sys.path:  # run as a script from anywhere
    sys.path.insert(0, str(REPO_ROOT))

import rerun as rr  # noqa: E402

from executive.recording.blueprint import SIM_TIMELINE  # noqa: E402
from executive.recording.reader import verify_recording  # noqa: E402
from executive.trial import TrialRequest, run_trial  # noqa: E402

CHROMIUM_FLAGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--use-gl=angle",
    "--use-angle=swiftshader",
)


# ----------------------------------------------------------- protobuf, by hand
def _varint(value: int) -> bytes:
    out = bytearray()
    while True:
        low, value = value & 0x7F, value >> 7
        out.append(low | (0x80 if value else 0))
        if not value:
            return bytes(out)


def _field(number: int, payload: bytes | int) -> bytes:
    if isinstance(payload, int):
        return _varint(number << 3) + _varint(payload)
    return _varint(number << 3 | 2) + _varint(len(payload)) + payload


def _fields(data: bytes) -> list[tuple[int, bytes | int]]:
    """Top-level fields of an encoded message: (number, bytes or int)."""
    out: list[tuple[int, bytes | int]] = []
    i = 0

    def varint() -> int:
        nonlocal i
        value = shift = 0
        while True:
            byte = data[i]
            i += 1
            value |= (byte & 0x7F) << shift
            shift += 7
            if byte < 0x80:
                return value

    while i < len(data):
        key = varint()
        number, wire = key >> 3, key & 7
        if wire == 0:
            out.append((number, varint()))
        elif wire == 2:
            n = varint()
            out.append((number, data[i : i + n]))
            i += n
        elif wire in (1, 5):
            i += 8 if wire == 1 else 4
        else:
            raise ValueError(f"wire type {wire} in a viewer state")
    return out


def _sub(data: bytes | int, number: int) -> list[bytes | int]:
    return (
        [v for n, v in _fields(data) if n == number] if isinstance(data, bytes) else []
    )


def set_time_request(timeline: str, time_s: float) -> bytes:
    """Encode ``ViewerControlRequest{set_time_cursor}``, paused at ``time_s`` [s]."""
    cursor = (
        _field(2, _field(1, timeline.encode()))  # Timeline{name}
        + _field(3, _field(1, round(time_s * 1e9)))  # TimelineTime{time [ns]}
        + _field(5, 1)  # PLAY_STATE_PAUSED
    )
    return _field(6, cursor)


def loaded_until_s(state: bytes, timeline: str) -> float | None:
    """The end of ``timeline`` [s] once nothing is loading any more, else ``None``."""
    if _sub(state, 7):  # GetStateResponse.loading
        return None
    ends = [
        end
        for recording in _sub(state, 3)  # recordings
        for line in _sub(recording, 2)  # ViewerTimeline
        if any(_sub(name, 1) == [timeline.encode()] for name in _sub(line, 1))
        for span in _sub(line, 3)  # TimeRange
        for end in _sub(span, 2)
    ]
    return max(int(e) for e in ends) / 1e9 if ends else None


# ------------------------------------------------------------------ DevTools
class _DevTools:
    """The smallest WebSocket client that talks Chromium's DevTools protocol."""

    def __init__(self, url: str) -> None:
        parts = urllib.parse.urlparse(url)
        host, port = parts.hostname or "127.0.0.1", parts.port or 80
        self._sock = socket.create_connection((host, port), timeout=120)
        key = base64.b64encode(os.urandom(16)).decode()
        self._sock.sendall(
            (
                f"GET {parts.path} HTTP/1.1\r\nHost: {host}:{port}\r\n"
                "Upgrade: websocket\r\nConnection: Upgrade\r\n"
                f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n"
            ).encode()
        )
        head = b""
        while b"\r\n\r\n" not in head:
            head += self._sock.recv(4096)
        head, self._buffer = head.split(b"\r\n\r\n", 1)
        if b" 101 " not in head.split(b"\r\n", 1)[0]:
            raise ConnectionError(f"DevTools refused the WebSocket: {head[:200]!r}")
        self._next_id = 0

    def call(self, method: str, **params: object) -> dict[str, object]:
        self._next_id += 1
        self._send(
            json.dumps({"id": self._next_id, "method": method, "params": params})
        )
        while True:
            message = json.loads(self._receive())
            if message.get("id") == self._next_id:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                result: dict[str, object] = message["result"]
                return result

    def evaluate(self, expression: str) -> object:
        """Evaluate JavaScript in the page (awaiting a promise) and return its value."""
        result = self.call(
            "Runtime.evaluate",
            expression=expression,
            awaitPromise=True,
            returnByValue=True,
        )
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression[:60]}...: {result['exceptionDetails']}")
        value = result["result"]
        return value.get("value") if isinstance(value, dict) else None

    def close(self) -> None:
        self._sock.close()

    def _send(self, text: str) -> None:
        data, mask = text.encode(), os.urandom(4)
        n = len(data)
        if n < 126:
            header = struct.pack("!BB", 0x81, 0x80 | n)
        elif n < 1 << 16:
            header = struct.pack("!BBH", 0x81, 0x80 | 126, n)
        else:
            header = struct.pack("!BBQ", 0x81, 0x80 | 127, n)
        masked = bytes(b ^ mask[i % 4] for i, b in enumerate(data))
        self._sock.sendall(header + mask + masked)

    def _read(self, n: int) -> bytes:
        while len(self._buffer) < n:
            chunk = self._sock.recv(1 << 20)
            if not chunk:
                raise ConnectionError("DevTools closed the WebSocket")
            self._buffer += chunk
        out, self._buffer = self._buffer[:n], self._buffer[n:]
        return out

    def _receive(self) -> bytes:
        parts = []
        while True:
            first, second = self._read(2)
            n = second & 0x7F
            if n == 126:
                (n,) = struct.unpack("!H", self._read(2))
            elif n == 127:
                (n,) = struct.unpack("!Q", self._read(8))
            parts.append(self._read(n))
            if first & 0x80:
                return b"".join(parts)


# -------------------------------------------------------------------- serving
def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def _wait_for_port(port: int, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    raise TimeoutError(f"nothing listens on port {port} after {timeout_s} s")


class _Files(http.server.SimpleHTTPRequestHandler):
    """Serves the recording's folder; the viewer fetches it from another port."""

    def end_headers(self) -> None:
        self.send_header("Access-Control-Allow-Origin", "*")
        super().end_headers()

    def log_message(self, format: str, *args: object) -> None:
        del format, args


def _stop(process: subprocess.Popen[bytes]) -> None:
    """End a process this script started, and its children (its own group)."""
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGTERM)
        try:
            process.wait(10)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait(10)


def screenshot(
    rrd: Path,
    out: Path,
    *,
    time_s: float,
    size: tuple[int, int] = (1600, 1000),
    load_timeout_s: float = 240.0,
    draw_s: float = 15.0,
) -> None:
    """Show ``rrd`` in the web viewer at ``time_s`` and save what Chromium shows.

    Args:
        rrd: the recording.
        out: the PNG to write.
        time_s: sim time to show [s].
        size: the page's width and height [px].
        load_timeout_s: real time allowed for the viewer to load the file [s].
        draw_s: real time to let the viewer draw after moving its cursor [s].

    Raises:
        SystemExit: chromium is not installed.
        TimeoutError: the viewer did not load the recording in time.
    """
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        raise SystemExit("chromium is missing: apt-get install -y chromium")
    web, files, devtools = _free_port(), _free_port(), _free_port()
    rr.serve_web_viewer(web_port=web, open_browser=False)
    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", files), functools.partial(_Files, directory=str(rrd.parent))
    )
    threading.Thread(target=server.serve_forever, daemon=True).start()
    source = f"http://127.0.0.1:{files}/{urllib.parse.quote(rrd.name)}"
    url = f"http://127.0.0.1:{web}/?url={urllib.parse.quote(source, safe='')}"
    profile = tempfile.mkdtemp(prefix="lucy-chromium-")
    browser: subprocess.Popen[bytes] | None = None
    try:
        _wait_for_port(web, 30.0)
        browser = subprocess.Popen(
            [
                chromium,
                *CHROMIUM_FLAGS,
                f"--user-data-dir={profile}",
                f"--window-size={size[0]},{size[1]}",
                f"--remote-debugging-port={devtools}",
                url,
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        _wait_for_port(devtools, 30.0)
        time.sleep(2.0)
        with urllib.request.urlopen(f"http://127.0.0.1:{devtools}/json/list") as r:
            pages = json.load(r)
        page = next(p for p in pages if p.get("type") == "page")
        client = _DevTools(page["webSocketDebuggerUrl"])
        try:
            client.call(
                "Emulation.setDeviceMetricsOverride",
                width=size[0],
                height=size[1],
                deviceScaleFactor=1,
                mobile=False,
            )
            deadline = time.monotonic() + load_timeout_s
            while True:
                state = client.evaluate(
                    "window._handle ? Array.from(window._handle.viewer_state()) : null"
                )
                end = (
                    loaded_until_s(bytes(state), SIM_TIMELINE)
                    if isinstance(state, list)
                    else None
                )
                if end is not None and end >= time_s:
                    break
                if time.monotonic() > deadline:
                    raise TimeoutError(f"the viewer did not load {rrd} in time")
                time.sleep(3.0)
            request = list(set_time_request(SIM_TIMELINE, time_s))
            client.evaluate(
                "window._handle.viewer_control(new Uint8Array("
                f"{request})).then(() => true)"
            )
            time.sleep(draw_s)  # the viewer has no "drawn" signal; wait in real time
            shot = client.call("Page.captureScreenshot", format="png")
        finally:
            client.close()
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_bytes(base64.b64decode(str(shot["data"])))
    finally:
        if browser is not None:
            _stop(browser)
        server.shutdown()
        shutil.rmtree(profile, ignore_errors=True)


def main(argv: list[str] | None = None) -> int:
    """Run a trial with a recording and screenshot it (see the module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    parser.add_argument("--task", default=str(REPO_ROOT / "configs/tasks/grasp.yaml"))
    parser.add_argument("--scene", default="dining_table")
    parser.add_argument("--object", default="noodle_box")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--out", type=Path, default=Path(__file__).with_name("collision.png")
    )
    parser.add_argument("--rrd", type=Path, help="keep the recording here")
    parser.add_argument(
        "--time-s", type=float, help="sim time to show (default: the failure)"
    )
    args = parser.parse_args(argv)

    folder = Path(tempfile.mkdtemp(prefix="lucy-rrd-"))
    rrd = (args.rrd or folder / "trial.rrd").resolve()
    record = run_trial(
        TrialRequest(
            task=Path(args.task),
            scene=args.scene,
            object=args.object,
            seed=args.seed,
            rrd=rrd,
        )
    )
    verify_recording(rrd)
    if args.time_s is not None:
        time_s = float(args.time_s)
    elif record.failure is not None:
        time_s = record.failure.sim_time_s
    else:
        time_s = record.sim_time_s
    print(
        f"{record.status} ({record.failure.reason.value if record.failure else '-'}); "
        f"{rrd} {rrd.stat().st_size / 1e6:.1f} MB; the viewer shows t = {time_s:.2f} s"
    )
    screenshot(rrd, args.out, time_s=time_s)
    print(f"wrote {args.out}")
    if args.rrd is None:
        shutil.rmtree(folder, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
