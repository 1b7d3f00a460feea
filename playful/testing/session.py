"""Who wants to hear of the runs :class:`playful.testing.Scenario` makes (the pytest plugin:
coverage across a session, the traces of a failed test)."""

from __future__ import annotations

from typing import Any, Callable

engine_listeners: list[Callable[[Any], None]] = []          # listener(engine), before it runs
result_listeners: list[Callable[[Any, Any], None]] = []     # listener(result, scenario), after


def engine_made(engine: Any) -> None:
    for listener in list(engine_listeners):
        listener(engine)


def result_made(result: Any, scenario: Any) -> None:
    for listener in list(result_listeners):
        listener(result, scenario)
