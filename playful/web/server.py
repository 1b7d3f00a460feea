"""The web view's server (aiohttp, in a thread of its own): one page and a WebSocket feed.

Every request needs the token printed with the URL (``?token=``), else 403. The feed
sends the page a ``hello``, the tree (``tree``: an SVG per shape of the tree, as
``playful graph`` draws it) and the ``state`` at the time the page follows — now, or a
time scrubbed to — at most :data:`UPDATES_PER_SECOND` times a second, and the
``timeline`` it asks for (a span, and the lanes it shows), and what a ``search`` found
(``found``). From a live run's page come ``command`` messages (pause, step, resume, push,
delete, break, unbreak, force, release); a replay has none.
"""

from __future__ import annotations

import asyncio
import ipaddress
import json
import math
import secrets
import threading
import time
from importlib import resources
from typing import Any, Callable

from ..engine.trace import _finite
from ..extras import require
from ..untrusted import MAX_MESSAGE_BYTES, InputError, loads, number
from .history import MAX_LANES, History
from .tree import DRAWN_AT_ONCE, PALETTE, TreeDrawer
from .view import state_message, traced_break

UPDATES_PER_SECOND = 10
TIMELINE_EVERY = 1.0  # seconds between timeline refreshes while events come
DUTY = 0.04           # at most this share of the time goes to making one page's messages


class AddressError(ValueError):
    """A ``[HOST:]PORT`` that is not one."""


def parse_address(text: str | None, default_host: str = "127.0.0.1") -> tuple[str, int]:
    """``PORT``, ``HOST:PORT`` or ``[IPv6]:PORT`` (port 0: any free port)."""
    if text is None or text == "":
        return default_host, 0
    host, port = default_host, text
    if text.startswith("["):
        inside, _, rest = text[1:].partition("]")
        host, port = inside, rest.lstrip(":")
    elif ":" in text:
        host, port = text.rsplit(":", 1)
    if not port.isdigit() or not 0 <= int(port) <= 65535 or not host:
        raise AddressError(f"{text!r} is not [HOST:]PORT (a port from 0 to 65535; 0 picks a free one)")
    return host, int(port)


def is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def url_of(host: str, port: int, token: str) -> str:
    shown = f"[{host}]" if ":" in host else host
    return f"http://{shown}:{port}/?token={token}"


def _dumps(message: dict[str, Any]) -> str:
    try:
        return json.dumps(message, separators=(",", ":"), allow_nan=False)
    except ValueError:
        return json.dumps(_finite(dict(message)), separators=(",", ":"), allow_nan=False)


#: The page runs only its own script and style (no inline script, no event handler attribute,
#: no ``javascript:`` link, nothing from another site), talks only to this server, and is
#: never framed: whatever text a trace or a client slips into the page stays text.
CONTENT_SECURITY_POLICY = ("default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self'; "
                           "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'")
SECURITY_HEADERS = {"Content-Security-Policy": CONTENT_SECURITY_POLICY, "X-Content-Type-Options": "nosniff",
                    "Referrer-Policy": "no-referrer", "X-Frame-Options": "DENY", "Cache-Control": "no-store"}
ASSETS = {"app.js": "text/javascript", "style.css": "text/css"}


def page_html(token: str = "") -> str:
    """The one page (no build step); its script and style are files of their own (``app.js``,
    ``style.css``), fetched with the token."""
    static = resources.files("playful.web") / "static"
    return (static / "index.html").read_text("utf-8").replace("TOKEN", token)


def asset(name: str) -> str:
    return (resources.files("playful.web") / "static" / name).read_text("utf-8")


class WebServer:
    """Serves one run: ``history`` (its events), ``now()`` (the engine time the page follows
    live), ``tick()`` (a live run's tick count: the pages update when it moves), ``control``
    (a live run's commands, or None), ``camera`` (or None)."""

    def __init__(self, program, history: History, *, frequency: float, script: str,
                 duration: float | None = None, now: Callable[[], float] | None = None,
                 tick: Callable[[], int] | None = None, control=None, camera=None,
                 live: bool = False) -> None:
        self.history = history
        self.frequency = frequency
        self.script = script
        self.duration = duration
        self.now = now
        self.tick = tick
        self.control = control
        self.camera = camera
        self.live = live
        self.token = secrets.token_urlsafe(16)
        self.program = program
        self.drawer = TreeDrawer(program)
        self.tree_version = 0
        self.run_over = False   # a live run that has ended (the page keeps showing it)
        self._loop: asyncio.AbstractEventLoop | None = None
        self._thread: threading.Thread | None = None
        self._runner = None
        self._ready = threading.Event()
        self._error: BaseException | None = None
        self.address: tuple[str, int] | None = None

    # -- the tree may change (a reloaded program): pages redraw it
    def set_program(self, program) -> None:
        self.program = program
        self.drawer = TreeDrawer(program)
        self.tree_version += 1

    # -- lifetime
    def start(self, host: str = "127.0.0.1", port: int = 0) -> str:
        """Serve in a daemon thread; returns the URL (with the token) once bound."""
        require("web", "the web view")
        self._thread = threading.Thread(target=self._serve, args=(host, port), daemon=True,
                                        name="playful-web")
        self._thread.start()
        self._ready.wait(30)
        if self._error is not None:
            raise self._error
        if self.address is None:
            raise OSError("the web server did not start")
        self.prepare()
        return url_of(self.address[0], self.address[1], self.token)

    def stop(self) -> None:
        loop = self._loop
        if loop is not None and self._runner is not None:
            future = asyncio.run_coroutine_threadsafe(self._runner.cleanup(), loop)
            try:
                future.result(5)
            except Exception:  # noqa: BLE001 - closing anyway
                pass
            loop.call_soon_threadsafe(loop.stop)
        if self._thread is not None:
            self._thread.join(5)

    def _serve(self, host: str, port: int) -> None:
        from aiohttp import web

        loop = self._loop = asyncio.new_event_loop()
        asyncio.set_event_loop(loop)
        try:
            app = web.Application(middlewares=[self._guard])
            app.router.add_get("/", self._page)
            for name in ASSETS:
                app.router.add_get("/" + name, self._asset)
            app.router.add_get("/ws", self._ws)
            app.router.add_get("/camera.jpg", self._camera)
            app.router.add_get("/state", self._state)
            runner = self._runner = web.AppRunner(app, access_log=None, handle_signals=False)
            loop.run_until_complete(runner.setup())
            site = web.TCPSite(runner, host, port)
            loop.run_until_complete(site.start())
            bound = runner.addresses[0] if runner.addresses else (host, port)  # port 0: the one given
            self.address = (host, bound[1])
        except BaseException as exc:  # noqa: BLE001 - reported by start()
            self._error = exc if isinstance(exc, OSError) else OSError(str(exc))
            self._ready.set()
            return
        self._ready.set()
        try:
            loop.run_forever()
        finally:
            loop.close()

    # -- HTTP
    @property
    def _web(self):
        from aiohttp import web

        return web

    def _authorized(self, request) -> bool:
        given = request.query.get("token", "")
        # compare_digest takes ASCII text only: any other token is simply not this one
        return given.isascii() and secrets.compare_digest(given, self.token)

    def _refusal(self, request) -> str | None:
        """Why a request is refused, or None: no token, a Host that is not this server (a page
        of another name resolved to a loopback address), an Origin of another site."""
        if not self._authorized(request):
            return "open the URL printed with its token"
        if not host_allowed(request.host, self.address):
            return "this server answers to its own address only"
        origin = request.headers.get("Origin")
        if origin is not None and not same_origin(origin, request.host):
            return "requests from another site are refused"
        return None

    async def _guard_impl(self, request, handler):
        if request.path == "/favicon.ico":
            return self._web.Response(status=404)
        refusal = self._refusal(request)
        if refusal is not None:
            return self._web.Response(status=403, text=f"403 Forbidden: {refusal}\n")
        response = await handler(request)
        response.headers.update(SECURITY_HEADERS)
        return response

    @property
    def _guard(self):
        from aiohttp import web

        @web.middleware
        async def guard(request, handler):
            return await self._guard_impl(request, handler)
        return guard

    async def _page(self, request):
        return self._web.Response(text=page_html(self.token), content_type="text/html", charset="utf-8")

    async def _asset(self, request):
        name = request.path.lstrip("/")
        return self._web.Response(text=asset(name), content_type=ASSETS[name], charset="utf-8")

    async def _camera(self, request):
        jpeg = self.camera.jpeg if self.camera is not None else None
        if jpeg is None:
            return self._web.Response(status=404, text="no camera picture\n")
        return self._web.Response(body=jpeg, content_type="image/jpeg", headers={"Cache-Control": "no-store"})

    async def _state(self, request):
        """The state as JSON (``?t=SECONDS``; none: now) — what the page gets, for scripts."""
        t = request.query.get("t")
        try:
            t = float(t) if t not in (None, "") else None
        except ValueError:
            return self._web.Response(status=400, text="t is a number of seconds\n")
        if t is not None and not math.isfinite(t):
            return self._web.Response(status=400, text="t is a finite number of seconds\n")
        loop = asyncio.get_running_loop()
        tree, state = await loop.run_in_executor(None, self.compose, t, None, None)
        return self._web.Response(text=_dumps(state), content_type="application/json")

    # -- what the page shows
    def hello(self) -> dict[str, Any]:
        return {"type": "hello", "live": self.live, "script": self.script, "frequency": self.frequency,
                "duration": self.duration, "palette": PALETTE, "camera": self.camera is not None,
                "commands": self.control is not None}

    def current_time(self) -> float:
        if self.now is not None:
            return self.now()
        return self.history.end

    def snapshot_at(self, t: float | None):
        """(the replay, its snapshot, the time) the page following ``t`` (None: now) shows."""
        now = self.current_time()
        at = now if t is None or t >= now else max(0.0, t)
        replay = self.history.state_at(at)  # not a command's events traced for the tick to come
        return replay, replay.snapshot(at), at

    def compose(self, t: float | None, collapsed, shape: str | None):
        """(the tree message if its shape is not ``shape``, the state message) at ``t``;
        ``collapsed`` None: what a big tree shows first (its deep subtrees closed)."""
        replay, snapshot, at = self.snapshot_at(t)
        now = self.current_time()
        if collapsed is None:
            collapsed = self.drawer.default_collapsed(snapshot.keys)
        drawn = self.drawer.draw(snapshot.keys, collapsed)
        tree = None
        if drawn["shape"] != shape:
            tree = {"type": "tree", "svg": drawn["svg"], "ids": drawn["ids"], "nodes": drawn["nodes"],
                    "hidden": drawn["hidden"], "collapsed": drawn["collapsed"], "total": drawn["total"],
                    "shape": drawn["shape"]}
        paused = bool(self.control is not None and self.control.paused and not self.run_over)
        state = state_message(replay, snapshot, drawn, frequency=self.frequency, end=max(now, self.history.end),
                              live=self.live and not self.run_over, paused=paused)
        state["follow"] = t is None
        state["shape"] = drawn["shape"]
        state["camera"] = self.camera.version if self.camera is not None and self.camera.jpeg else None
        state["camera_name"] = self.camera.name if self.camera is not None else None
        state["finished"] = self.run_over or (not self.live and self.history.finished)
        state["error"] = self.history.error
        state["faults"] = {path: self.history.fault_error(path, at) or "" for path in sorted(snapshot.faulted)}
        state["traced_break"] = traced_break(self.history.breaks_at(at, 0.5 / self.frequency), self.program)
        if self.control is not None:
            state.update(self.control.debug_state())  # breakpoints and forces (live runs)
            if self.run_over:
                state["break"] = None
        return tree, state

    def search(self, t: float | None, query: str) -> dict[str, Any]:
        """The ``found`` message: the nodes (:meth:`.tree.TreeDrawer.search`) and the memory keys
        that match ``query`` at ``t``."""
        replay, snapshot, _ = self.snapshot_at(t)
        wanted = query.strip().lower()
        keys = sorted(replay.memory) or sorted(k for ks in snapshot.keys.values() for k in ks)
        return {"type": "found", "query": query, "nodes": self.drawer.search(snapshot.keys, query),
                "keys": [k for k in keys if wanted and wanted in k.lower()][:50]}

    def prepare(self) -> None:
        """Lay out the tree a first page will show, ahead of it (in a thread of its own)."""
        def first_picture() -> None:
            try:
                self.compose(None, None, None)
            except Exception:  # noqa: BLE001 - the page's own request will say what is wrong
                pass
        threading.Thread(target=first_picture, daemon=True, name="playful-web-layout").start()

    async def _ws(self, request):
        web = self._web
        # Larger messages than MAX_MESSAGE_BYTES are read (up to twice that) to be refused
        # with a reason; beyond, aiohttp closes the socket.
        ws = web.WebSocketResponse(heartbeat=30, max_msg_size=2 * MAX_MESSAGE_BYTES)
        await ws.prepare(request)
        client = _Client(self, ws)
        await ws.send_str(_dumps(self.hello()))
        writer = asyncio.ensure_future(client.write_loop())
        try:
            async for message in ws:
                if message.type != web.WSMsgType.TEXT:
                    continue
                await client.receive(message.data)
        finally:
            writer.cancel()
        return ws


def _within(value: Any, low: float, high: float) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and low <= value <= high


def _window(t0: Any, t1: Any) -> tuple[float, float] | None:
    """A timeline's window from the page, or None (follow the whole run) when it is not one."""
    if _within(t0, 0.0, 1e12) and _within(t1, 0.0, 1e12) and t1 > t0:
        return float(t0), float(t1)
    return None


def host_allowed(host: str | None, address: tuple[str, int] | None) -> bool:
    """Whether a request's Host names this server: bound to a loopback address, only loopback
    names (``localhost``, ``127.0.0.1``, ``[::1]``) with its port, so a page of another name
    that resolves here (DNS rebinding) is refused; bound to another host, any name."""
    if address is None or not is_loopback(address[0]):
        return True
    if not host:
        return False
    name, port = _split_host(host.lower())
    return is_loopback(name) and port in ("", str(address[1]))


def same_origin(origin: str, host: str | None) -> bool:
    """Whether a browser's Origin is this page's own (``http(s)://`` and the request's Host)."""
    for scheme in ("http://", "https://"):
        if origin.startswith(scheme):
            return host is not None and origin[len(scheme):].lower() == host.lower()
    return False


def _split_host(host: str) -> tuple[str, str]:
    """A Host header's name and port (``""`` when it names none)."""
    if host.startswith("["):
        name, _, rest = host[1:].partition("]")
        return name, rest[1:] if rest.startswith(":") else rest
    if host.count(":") == 1:
        name, _, port = host.partition(":")
        return name, port
    return host, ""


class _Client:
    """One page: the time it follows (None: now), what it collapsed, what it was sent."""

    def __init__(self, server: WebServer, ws) -> None:
        self.server = server
        self.ws = ws
        self.seek: float | None = None
        self.collapsed: set[str] | None = None   # None: what the server opens a tree with
        self.total = 0                            # nodes of the whole tree, last drawn
        self.shape: str | None = None
        self.window: tuple[float, float] | None = None
        self.width = 1000
        self.lanes = (0, MAX_LANES)   # the first lane the page shows, and how many
        self.dirty = True
        self.sent_version = -1
        self.tree_version = server.tree_version
        self.timeline_version = -1
        self.timeline_at = 0.0
        self.timeline_wanted = True

    async def receive(self, text: str) -> None:
        """One message from the page; one that cannot be read gets an ``error`` with the reason
        (nothing a client sends ends the run or this page)."""
        try:
            message = loads(text)
            if not isinstance(message, dict):
                raise InputError("not a JSON object")
            await self.obey(message)
        except InputError as exc:
            await self.ws.send_str(_dumps({"type": "error", "message": str(exc)}))
        self.dirty = True

    async def obey(self, message: dict[str, Any]) -> None:
        kind = message.get("type")
        if kind == "seek":
            t = message.get("t")
            self.seek = None if t is None else max(0.0, number(t, "seek: t"))
        elif kind == "collapse":
            paths = message.get("paths")
            if isinstance(paths, list):
                if not paths and self.total > DRAWN_AT_ONCE:
                    raise InputError(f"{self.total:,} nodes are too many to draw at once: open subtrees one by one")
                self.collapsed = {p for p in paths if isinstance(p, str)}
        elif kind == "search":
            query = message.get("query")
            if not isinstance(query, str) or len(query) > 1000:
                raise InputError("search: the query is a string (at most 1,000 characters)")
            loop = asyncio.get_running_loop()
            found = await loop.run_in_executor(None, self.server.search, self.seek, query)
            await self.ws.send_str(_dumps(found))
        elif kind == "timeline":
            self.window = _window(message.get("t0"), message.get("t1"))
            width = message.get("width")
            self.width = int(width) if _within(width, 10, 10000) else 1000
            first, count = message.get("first"), message.get("count")
            self.lanes = (int(first) if _within(first, 0, 1e9) else 0,
                          int(count) if _within(count, 1, MAX_LANES) else MAX_LANES)
            self.timeline_wanted = True
        elif kind == "command":
            await self.command(message)

    async def command(self, message: dict[str, Any]) -> None:
        from .live import CommandError

        control = self.server.control
        if control is None or self.server.run_over:
            await self.ws.send_str(_dumps({"type": "error", "message": "commands need a live run"}))
            return
        try:
            fields = control.submit(message)
        except CommandError as exc:
            await self.ws.send_str(_dumps({"type": "error", "message": str(exc)}))
            return
        await self.ws.send_str(_dumps({"type": "ack", **fields}))

    def state_text(self):
        """(the tree message or None, the state message as JSON text), off the event loop."""
        collapsed = tuple(self.collapsed) if self.collapsed is not None else None
        tree, state = self.server.compose(self.seek, collapsed, self.shape)
        if tree is not None:
            self.shape, self.total = tree["shape"], tree["total"]
        return tree, _dumps(state)

    def timeline_text(self, t0: float, t1: float) -> str:
        timeline = self.server.history.timeline(t0, t1, self.width, *self.lanes)
        timeline["type"] = "timeline"
        timeline["follow"] = self.window is None
        return _dumps(timeline)

    async def write_loop(self) -> None:
        loop = asyncio.get_running_loop()
        server = self.server
        period = 1.0 / UPDATES_PER_SECOND
        timeline_every = TIMELINE_EVERY
        try:
            while not self.ws.closed:
                began = time.perf_counter()
                cost = 0.0
                version = (server.history.version, server.tick() if server.tick else 0, server.run_over,
                           server.control.paused if server.control else False,
                           server.camera.version if server.camera else 0)
                if server.tree_version != self.tree_version:
                    self.tree_version, self.shape = server.tree_version, None
                    self.dirty = True
                if self.dirty or (self.seek is None and version != self.sent_version):
                    self.dirty = False
                    self.sent_version = version
                    started = time.perf_counter()
                    tree, text = await loop.run_in_executor(None, self.state_text)
                    if tree is None:  # a new shape's layout is rare and not the engine's to bear
                        cost += time.perf_counter() - started
                    if tree is not None:
                        await self.ws.send_str(_dumps(tree))
                    await self.ws.send_str(text)
                now = time.perf_counter()
                if self.timeline_wanted or (server.history.version != self.timeline_version
                                            and now - self.timeline_at >= timeline_every):
                    self.timeline_wanted = False
                    self.timeline_version = server.history.version
                    self.timeline_at = now
                    end = max(server.current_time(), server.history.end)
                    t0, t1 = self.window if self.window is not None else (0.0, max(end, 1e-3))
                    text = await loop.run_in_executor(None, self.timeline_text, t0, t1)
                    spent = time.perf_counter() - now
                    timeline_every = max(TIMELINE_EVERY, spent / DUTY)
                    await self.ws.send_str(text)
                # A big tree's messages cost the engine (the GIL): keep them to DUTY of the time.
                await asyncio.sleep(min(max(period - (time.perf_counter() - began), cost / DUTY - cost, 0.0), 2.0))
        except (ConnectionError, RuntimeError, asyncio.CancelledError):
            return
