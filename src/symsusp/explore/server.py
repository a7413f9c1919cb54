"""Serve the explorer's page on 127.0.0.1 (Bokeh server; its scripts and styles come from
the same server, nothing from the internet)."""

from __future__ import annotations

import signal
import socket
import sys
import webbrowser

from symsusp.core.errors import InputError
from symsusp.explore.design import Explorer

ADDRESS = "127.0.0.1"


def free_port() -> int:
    """A port nobody listens on now (for ``--port 0``)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((ADDRESS, 0))
        return s.getsockname()[1]


def require_port_free(port: int) -> None:
    """Raise :class:`InputError` when ``port`` on 127.0.0.1 cannot be listened on."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        try:
            s.bind((ADDRESS, port))
        except OSError as exc:
            raise InputError(parameter="--port", value=port,
                             detail=f"cannot be listened on at {ADDRESS} ({exc.strerror}); "
                                    "choose another, or 0 for a free one") from None


def _no_delay() -> None:
    """Send the page's updates at once: Bokeh writes each message as several websocket
    frames, and with Nagle's algorithm the second waits for the first's delayed ACK
    (40 ms on Linux), which doubled a 30 ms update (measured in bench/explore.py)."""
    from bokeh.server.views.ws import WSHandler
    if getattr(WSHandler, "_symsusp_no_delay", False):
        return
    opened = WSHandler.open

    def open_without_delay(self):
        self.set_nodelay(True)
        return opened(self)

    WSHandler.open = open_without_delay
    WSHandler._symsusp_no_delay = True


def serve(explorer: Explorer, port: int = 5006, open_browser: bool = True,
          stream=None) -> int:
    """Serve the page until Ctrl-C (or SIGTERM); return 0.

    The first line on ``stream`` (default stdout) is ``symsusp explore: serving URL``, once
    the server listens.
    """
    from bokeh.application import Application
    from bokeh.application.handlers.function import FunctionHandler
    from bokeh.server.server import Server

    from symsusp.explore.page import build_document
    stream = stream or sys.stdout
    _no_delay()
    port = free_port() if port == 0 else port
    require_port_free(port)
    app = Application(FunctionHandler(lambda doc: build_document(doc, explorer)))
    origins = [f"{ADDRESS}:{port}", f"localhost:{port}"]
    server = Server({"/": app}, port=port, address=ADDRESS, allow_websocket_origin=origins,
                    num_procs=1)
    server.start()
    url = f"http://{ADDRESS}:{port}/"
    print(f"symsusp explore: serving {url} (Ctrl-C stops)", file=stream, flush=True)
    loop = server.io_loop
    previous = signal.signal(signal.SIGTERM,
                             lambda *_: loop.add_callback_from_signal(loop.stop))
    if open_browser:
        loop.add_callback(lambda: webbrowser.open(url))
    try:
        loop.start()
    except KeyboardInterrupt:
        pass
    finally:
        signal.signal(signal.SIGTERM, previous)
        server.stop()
        print("symsusp explore: stopped", file=stream, flush=True)
    return 0


__all__ = ["ADDRESS", "free_port", "require_port_free", "serve"]
