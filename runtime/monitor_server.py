"""The live monitor's web server: the page, the network's description and a websocket of frames.

`MonitorServer` runs an aiohttp application on its own event loop in a background thread, bound
to 127.0.0.1 unless told otherwise. It serves

- `/`, `/monitor.js`, `/monitor.css`: the page (`ib2c/runtime/monitor_page/`);
- `/network`: the network, its graph, params, world and robot as JSON
  (`ib2c.runtime.monitor_description`);
- `/live`: a websocket. A page that connects is sent the history (`{"type": "history",
  "frames": [...]}`) and the controls' status, then every frame and status as it is
  published; it sends commands (`{"command": "pause"}`, …, see
  `ib2c.runtime.monitor_session`) and is answered `{"type": "refused", "reason": ...}` for
  one that is not carried out.

`publish` may be called from any thread: the frame is encoded there and handed to the loop.
"""

from __future__ import annotations

import asyncio
import json
import threading
from importlib import resources
from typing import Any

from aiohttp import WSMsgType, web

from ib2c.runtime.monitor_session import CommandRefused

PAGE_FILES = {"/": ("index.html", "text/html"), "/monitor.js": ("monitor.js", "text/javascript"),
              "/monitor.css": ("monitor.css", "text/css")}


def _page(name: str) -> str:
    return resources.files("ib2c.runtime").joinpath("monitor_page", name).read_text("utf-8")


class MonitorServer:
    """Serves one session's page (see the module docstring).

    Args:
        session: gives `frames()`, `status()` and `submit(command)`
            (`ib2c.runtime.monitor_session.MonitorSession` or a recorded trace's replay).
        description: the `/network` document.
        host: the address to bind.
        port: the port; 0 picks a free one.
    """

    def __init__(self, session: Any, description: dict, host: str = "127.0.0.1",
                 port: int = 0) -> None:
        self.session = session
        self.description = json.dumps(description)
        self.host = host
        self.port = port
        self.clients: set[web.WebSocketResponse] = set()
        self.loop: asyncio.AbstractEventLoop | None = None
        self.thread: threading.Thread | None = None
        self.ready = threading.Event()
        self.failure: BaseException | None = None
        self.runner: web.AppRunner | None = None

    @property
    def url(self) -> str:
        """Where the page is (once started)."""
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"http://{host}:{self.port}/"

    def start(self) -> str:
        """Start serving in a background thread; return the page's URL.

        Raises:
            OSError: when the address cannot be bound.
        """
        self.thread = threading.Thread(target=self._serve, name="ib2c-monitor", daemon=True)
        self.thread.start()
        self.ready.wait()
        if self.failure is not None:
            raise self.failure
        return self.url

    def stop(self) -> None:
        """Close every page's connection and stop the server."""
        if self.loop is None or self.thread is None:
            return
        asyncio.run_coroutine_threadsafe(self._shutdown(), self.loop).result(timeout=10)
        self.loop.call_soon_threadsafe(self.loop.stop)
        self.thread.join(timeout=10)
        self.loop = None

    def publish(self, message: dict) -> None:
        """Send a frame or status to every page (from any thread)."""
        if self.loop is not None and self.clients:
            self.loop.call_soon_threadsafe(self._broadcast, json.dumps(message))

    def _serve(self) -> None:
        loop = asyncio.new_event_loop()
        asyncio.set_event_loop(loop)
        try:
            loop.run_until_complete(self._open())
        except BaseException as error:  # noqa: BLE001 - handed to start()
            self.failure = error
            self.ready.set()
            loop.close()
            return
        self.loop = loop
        self.ready.set()
        loop.run_forever()
        loop.close()

    async def _open(self) -> None:
        app = web.Application()
        for route in PAGE_FILES:
            app.router.add_get(route, self._static)
        app.router.add_get("/network", self._network)
        app.router.add_get("/live", self._live)
        self.runner = web.AppRunner(app, access_log=None)
        await self.runner.setup()
        site = web.TCPSite(self.runner, self.host, self.port)
        await site.start()
        server = getattr(site, "_server", None)
        if server is not None and server.sockets:
            self.port = server.sockets[0].getsockname()[1]

    async def _shutdown(self) -> None:
        for client in list(self.clients):
            await client.close()
        if self.runner is not None:
            await self.runner.cleanup()

    async def _static(self, request: web.Request) -> web.Response:
        name, kind = PAGE_FILES[request.path]
        return web.Response(text=_page(name), content_type=kind)

    async def _network(self, request: web.Request) -> web.Response:
        return web.Response(text=self.description, content_type="application/json")

    def _broadcast(self, text: str) -> None:
        for client in list(self.clients):
            if not client.closed:
                asyncio.ensure_future(client.send_str(text))

    async def _live(self, request: web.Request) -> web.WebSocketResponse:
        socket = web.WebSocketResponse(heartbeat=30.0)
        await socket.prepare(request)
        # history and joining in one step of the loop: a frame published meanwhile is sent
        # again live, and the page drops frames it has (by cycle)
        history = json.dumps({"type": "history", "frames": self.session.frames()})
        self.clients.add(socket)
        try:
            await socket.send_str(history)
            await socket.send_str(json.dumps(self.session.status()))
            async for message in socket:
                if message.type != WSMsgType.TEXT:
                    continue
                try:
                    command = json.loads(message.data)
                    if not isinstance(command, dict):
                        raise CommandRefused("a command is a JSON object")
                    self.session.submit(command)
                except (CommandRefused, json.JSONDecodeError) as error:
                    await socket.send_str(json.dumps({"type": "refused",
                                                      "reason": str(error)}))
        finally:
            self.clients.discard(socket)
        return socket
