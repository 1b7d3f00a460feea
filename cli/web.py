"""``playful run --web`` and ``--commands``: the live view joined to one run, kept out of
``run.py`` (which calls :func:`prepare`, :meth:`LiveWeb.attach` and :meth:`LiveWeb.finish`)."""

from __future__ import annotations

import sys
import threading
from pathlib import Path

from .common import EXIT_FAILED, EXIT_USAGE


class WebSetupError(Exception):
    """A ``--web`` or ``--commands`` that cannot be used; ``code`` is the exit code."""

    def __init__(self, message: str, code: int) -> None:
        super().__init__(message)
        self.code = code


def announce(url: str, host: str) -> None:
    """The URL on stdout as one flushed line; a warning for a host others can reach."""
    from playful.web.server import is_loopback

    if not is_loopback(host):
        print(f"playful: warning: serving on {host}, reachable from other machines; anyone with the URL "
              "(and its token) can see this run and, live, pause it and change its memory", file=sys.stderr)
    sys.stdout.write(url + "\n")
    sys.stdout.flush()


class _Waiter:
    """Stands for the engine once the run is over: a signal ends the serving."""

    def __init__(self, trace) -> None:
        self.trace = trace
        self.done = threading.Event()

    def request_stop(self, reason: str = "interrupt") -> None:
        self.done.set()


def wait_for_signal(signals, trace=None) -> None:
    """Serve until Ctrl-C, SIGTERM or SIGHUP (the main thread waits in short slices)."""
    from playful.engine.trace import Trace

    waiter = _Waiter(trace if trace is not None else Trace())
    signals.attach(waiter)
    while not waiter.done.wait(0.25):
        pass


class LiveWeb:
    """The web view of one run (``--web``) and the commands it re-applies (``--commands``)."""

    def __init__(self, request) -> None:
        from playful.web.history import History
        from playful.web.server import AddressError, parse_address

        self.request = request
        self.address = None
        self.history = None
        self.server = None
        self.replay_events = None
        if request.web is not None:
            try:
                self.address = parse_address(request.web)
            except AddressError as exc:
                raise WebSetupError(f"--web: {exc}", EXIT_USAGE) from None
            self.history = History()
        if request.commands_path:
            from playful.graph.snapshot import TraceError, read_trace

            try:
                self.replay_events = read_trace(Path(request.commands_path))
            except TraceError as exc:
                raise WebSetupError(str(exc), EXIT_FAILED) from None

    @property
    def observers(self) -> tuple:
        return (self.history.add,) if self.history is not None else ()

    def attach(self, engine, loaded, backend=None) -> None:
        """Install the commands' gate and start serving (the URL is printed)."""
        from playful.web.live import Camera, CommandError, CommandReplay, LiveControl

        if self.replay_events is not None:
            try:
                CommandReplay(engine, self.replay_events)
            except CommandError as exc:
                raise WebSetupError(f"{self.request.commands_path}: a command that cannot be applied: {exc}",
                                    EXIT_FAILED) from None
        if self.history is None:
            return
        from playful.web.server import WebServer

        control = LiveControl(engine) if self.replay_events is None else None
        camera = Camera(engine, backend) if backend is not None and hasattr(backend, "head_camera") else None
        clock = engine.clock
        self.server = WebServer(loaded.ir, self.history, frequency=engine.frequency, script=self.request.display,
                                duration=self.request.duration, now=lambda: max(clock.now, 0.0),
                                tick=lambda: clock.tick + 1, control=control, camera=camera, live=True)
        server = self.server
        engine.on_reload.append(lambda engine, reload: server.set_program(engine.program))  # --watch
        server = self.server
        engine.on_reload.append(lambda engine, report: server.set_program(engine.program))  # --watch
        host, port = self.address
        try:
            url = self.server.start(host, port)
        except OSError as exc:
            raise WebSetupError(f"--web {self.request.web}: cannot serve: {exc.strerror or exc}", EXIT_USAGE) from None
        announce(url, host)

    def finish(self, signals, reason: str) -> None:
        """After the run: keep serving its view until a signal (not after one ended the run)."""
        if self.server is None:
            return
        self.server.run_over = True
        self.history.finished = True
        self.history.touch()
        try:
            if reason != "interrupt":
                print("playful: the run has ended; its view is served until Ctrl-C", file=sys.stderr)
                wait_for_signal(signals)
        finally:
            self.server.stop()
