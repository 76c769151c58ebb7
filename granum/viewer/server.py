"""The viewer's local web server: Python's standard library, bound to 127.0.0.1 only.

Routes (all GET):

- ``/`` and ``/static/…``: the page (:mod:`granum.viewer`, files in ``static/``);
- ``/api/index``: JSON — frame times of particles and walls, point fields, series columns
  (the page polls it to follow a run in progress);
- ``/api/particles?frame=I&field=NAME``: binary (:func:`granum.viewer.data.pack`) — positions,
  radii and the field (vectors as magnitudes) of particle frame I, with its range in frame I;
- ``/api/range?field=NAME``: JSON — the field's range over every particle frame so far (the
  page's default colour range, so that colours do not rescale from frame to frame);
- ``/api/walls?time=T``: binary — vertices and triangles of the wall frame nearest time T;
- ``/api/series``: JSON — ``series.csv`` by column, with units.

Every binary reply carries ``X-Granum-Seconds``: the server's time to build it (the frame read
with meshio and packed), reported by ``benchmarks/viewer.py``.
"""

from __future__ import annotations

import json
import posixpath
import sys
import threading
import time
import webbrowser
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from urllib.parse import parse_qs, urlparse

from ..errors import ConfigurationError
from .data import RunFolder, pack

STATIC_TYPES = {".html": "text/html; charset=utf-8", ".js": "text/javascript; charset=utf-8",
                ".css": "text/css; charset=utf-8"}


def _static(name: str) -> bytes | None:
    folder = resources.files("granum.viewer") / "static"
    # only the page's own files: no sub-folders, nothing hidden, known types
    if "/" in name or name.startswith(".") or posixpath.splitext(name)[1] not in STATIC_TYPES:
        return None
    item = folder / name
    return item.read_bytes() if item.is_file() else None


class Handler(BaseHTTPRequestHandler):
    run: RunFolder  # set on the subclass made by make_server
    quiet = True

    def log_message(self, format, *args):  # noqa: A002 - the base class's name
        if not self.quiet:
            super().log_message(format, *args)

    def _send(self, body: bytes, kind: str, status=HTTPStatus.OK, extra=None):
        self.send_response(status)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")  # a run in progress changes under us
        for key, value in (extra or {}).items():
            self.send_header(key, value)
        self.end_headers()
        self.wfile.write(body)

    def _json(self, value, status=HTTPStatus.OK):
        self._send(json.dumps(value).encode(), "application/json", status)

    def do_GET(self):  # noqa: N802 - http.server's name
        url = urlparse(self.path)
        query = {k: v[-1] for k, v in parse_qs(url.query).items()}
        try:
            if url.path in ("/", "/index.html"):
                self._send(_static("index.html"), STATIC_TYPES[".html"])
            elif url.path.startswith("/static/"):
                name = url.path[len("/static/"):]
                body = _static(name)
                if body is None:
                    self._json({"error": f"no such file: {name}"}, HTTPStatus.NOT_FOUND)
                else:
                    self._send(body, STATIC_TYPES[posixpath.splitext(name)[1]])
            elif url.path == "/api/index":
                self._json(self.run.index())
            elif url.path == "/api/range":
                self._json(self.run.run_range(query.get("field") or "radius"))
            elif url.path == "/api/series":
                self._json(self.run.series())
            elif url.path == "/api/particles":
                start = time.perf_counter()
                header, arrays = self.run.particles(_integer(query, "frame"), query.get("field"))
                body = pack(header, arrays)
                self._send(body, "application/octet-stream",
                           extra={"X-Granum-Seconds": f"{time.perf_counter() - start:.6f}"})
            elif url.path == "/api/walls":
                start = time.perf_counter()
                header, arrays = self.run.walls(_number(query, "time"))
                body = pack(header, arrays)
                self._send(body, "application/octet-stream",
                           extra={"X-Granum-Seconds": f"{time.perf_counter() - start:.6f}"})
            else:
                self._json({"error": f"no such page: {url.path}"}, HTTPStatus.NOT_FOUND)
        except ConfigurationError as error:
            self._json({"error": str(error)}, HTTPStatus.BAD_REQUEST)
        except (BrokenPipeError, ConnectionResetError):
            pass  # the page went away mid-reply


def _integer(query: dict, key: str) -> int:
    try:
        return int(query[key])
    except (KeyError, ValueError):
        raise ConfigurationError(key, query.get(key), "a whole number (query parameter)") from None


def _number(query: dict, key: str) -> float:
    try:
        return float(query[key])
    except (KeyError, ValueError):
        raise ConfigurationError(key, query.get(key), "a number (query parameter)") from None


def make_server(folder, port: int = 0, host: str = "127.0.0.1") -> ThreadingHTTPServer:
    """A server for the run in ``folder`` on ``host:port`` (port 0: any free port; read it
    from ``server.server_address``). Not started: call ``serve_forever``."""
    if not 0 <= int(port) <= 65535:
        raise ConfigurationError("--port", port, "a whole number in [0, 65535] (0: any free)")
    run = RunFolder(folder)
    handler = type("RunHandler", (Handler,), {"run": run})
    try:
        server = ThreadingHTTPServer((host, int(port)), handler)
    except OSError as error:
        raise ConfigurationError("--port", port, f"a free port ({error.strerror}); try "
                                 "another, or 0 for any free port") from error
    server.daemon_threads = True
    threading.Thread(target=run.prefetch, daemon=True).start()
    return server


def start(folder, port: int = 0) -> tuple[ThreadingHTTPServer, str]:
    """Serve ``folder`` from a background thread; returns the server and the page's URL."""
    server = make_server(folder, port)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    host, number = server.server_address[:2]
    return server, f"http://{host}:{number}/"


def serve(folder, port: int = 8765, open_browser: bool = True) -> None:
    """Serve the run until Ctrl-C (what ``granum view`` does)."""
    server = make_server(folder, port)
    host, number = server.server_address[:2]
    url = f"http://{host}:{number}/"
    print(f"granum: viewing {folder} at {url}  (Ctrl-C to stop)", file=sys.stderr)
    if open_browser:
        threading.Timer(0.3, webbrowser.open, (url,)).start()
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.server_close()
