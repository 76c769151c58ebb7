"""Headless Chromium driven over the DevTools protocol, for the viewer's tests and benchmark.

Chromium speaks the protocol over a pipe (``--remote-debugging-pipe``: it reads commands on
file descriptor 3 and writes replies on 4, each a JSON message ending in a NUL byte), so no
WebSocket library and no network port are needed. WebGL runs on SwiftShader, Chromium's CPU
renderer, so no GPU is needed either.
"""

from __future__ import annotations

import base64
import fcntl
import json
import os
import shutil
import subprocess
import tempfile
import threading
import time

CANDIDATES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")


def find_chromium() -> str | None:
    """The Chromium executable: ``GRANUM_CHROMIUM`` if set, else the first on PATH."""
    chosen = os.environ.get("GRANUM_CHROMIUM")
    if chosen:
        return chosen if os.access(chosen, os.X_OK) else None
    for name in CANDIDATES:
        found = shutil.which(name)
        if found:
            return found
    return None


def _above(descriptor: int, lowest: int) -> int:
    if descriptor > lowest:
        return descriptor
    moved = fcntl.fcntl(descriptor, fcntl.F_DUPFD_CLOEXEC, lowest + 1)
    os.close(descriptor)
    return moved


class BrowserError(RuntimeError):
    pass


class Chromium:
    """One headless Chromium with one page of ``width`` × ``height`` CSS pixels (scale 1)."""

    def __init__(self, executable: str | None = None, width: int = 900, height: int = 600):
        executable = executable or find_chromium()
        if executable is None:
            raise BrowserError("no Chromium found (install Debian's chromium package or set "
                               "GRANUM_CHROMIUM)")
        self.profile = tempfile.mkdtemp(prefix="granum-chromium-")
        to_browser, self._write = os.pipe()
        self._read, from_browser = os.pipe()
        # the child's dup2 onto 3 and 4 must not overwrite one end with the other: move both
        # above 4 first (a process with few files open gets its pipes at 3 and 4 themselves)
        to_browser, from_browser = (_above(to_browser, 4), _above(from_browser, 4))

        def descriptors():  # in the child: the protocol's fds 3 (commands) and 4 (replies)
            os.dup2(to_browser, 3)
            os.dup2(from_browser, 4)

        self.process = subprocess.Popen(
            [executable, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
             "--no-first-run", "--disable-background-networking", "--disable-component-update",
             "--disable-sync", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
             "--hide-scrollbars", "--mute-audio", f"--user-data-dir={self.profile}",
             f"--window-size={width},{height}", "--remote-debugging-pipe", "about:blank"],
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
            close_fds=False, preexec_fn=descriptors)
        os.close(to_browser)
        os.close(from_browser)
        self._next = 0
        self._replies: dict[int, dict] = {}
        self._arrived = threading.Condition()
        self._closed = False
        threading.Thread(target=self._listen, daemon=True).start()
        try:
            target = self.call("Target.createTarget", url="about:blank")["targetId"]
            self.session = self.call("Target.attachToTarget", targetId=target,
                                     flatten=True)["sessionId"]
            self.call("Emulation.setDeviceMetricsOverride", session=True, width=width,
                      height=height, deviceScaleFactor=1, mobile=False)
        except (BrowserError, OSError) as error:
            self.close()
            raise BrowserError(f"Chromium ({executable}) did not start: {error}") from error

    def _listen(self):
        buffer = b""
        while True:
            try:
                chunk = os.read(self._read, 1 << 20)
            except OSError:
                chunk = b""
            if not chunk:
                with self._arrived:
                    self._closed = True
                    self._arrived.notify_all()
                return
            buffer += chunk
            *messages, buffer = buffer.split(b"\0")
            for raw in messages:
                message = json.loads(raw)
                if "id" in message:
                    with self._arrived:
                        self._replies[message["id"]] = message
                        self._arrived.notify_all()

    def call(self, method: str, session: bool = False, timeout: float = 60.0, **params):
        self._next += 1
        number = self._next
        message = {"id": number, "method": method, "params": params}
        if session:
            message["sessionId"] = self.session
        try:
            os.write(self._write, json.dumps(message).encode() + b"\0")
        except BrokenPipeError as error:
            raise BrowserError(f"{method}: the browser has exited") from error
        deadline = time.monotonic() + timeout
        with self._arrived:
            while number not in self._replies:
                left = deadline - time.monotonic()
                if self._closed or left <= 0:
                    raise BrowserError(f"no reply to {method} (browser "
                                       f"{'exited' if self._closed else 'timed out'})")
                self._arrived.wait(left)
            reply = self._replies.pop(number)
        if "error" in reply:
            raise BrowserError(f"{method}: {reply['error']}")
        return reply.get("result", {})

    def navigate(self, url: str) -> None:
        self.call("Page.navigate", session=True, url=url)

    def evaluate(self, expression: str):
        result = self.call("Runtime.evaluate", session=True, expression=expression,
                           returnByValue=True)
        if "exceptionDetails" in result:
            raise BrowserError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")

    def wait_for(self, expression: str, timeout: float = 60.0, poll: float = 0.02):
        """Poll ``expression`` until it is truthy; returns its value."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                value = self.evaluate(expression)
            except BrowserError:
                value = None  # the page is between documents
            if value:
                return value
            time.sleep(poll)
        raise BrowserError(f"timed out after {timeout} s waiting for {expression}")

    def screenshot(self) -> bytes:
        """The page as PNG bytes (what the screen shows, CSS pixels at scale 1)."""
        data = self.call("Page.captureScreenshot", session=True, format="png")["data"]
        return base64.b64decode(data)

    def close(self) -> None:
        if self.process.poll() is None:
            try:
                self.call("Browser.close", timeout=5)
            except BrowserError:
                pass
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        os.close(self._write)
        shutil.rmtree(self.profile, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
