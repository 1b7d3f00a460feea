"""Robots as plugins: the public :class:`Backend` every robot implements, and how a run names one.

    from playful.robots import Backend, load

    backend = load("nao", seed=3, options={"balls": "2"})   # a registered name
    backend = load("my_robots:Cart")                         # MODULE:ATTR
    backend = load("robots/cart.py:Cart", options={"speed": "0.5"})  # FILE.py:ATTR

A name is an entry point of the group ``playful.robots`` (``playful robots`` lists them); the
factory it leads to is called as ``factory(seed=SEED, options=OPTIONS)`` and returns a
:class:`Backend`. See docs/robots.md.
"""

from .backend import Backend, NullBackend
from .errors import RobotError, SimError
from .registry import (GROUP, Registered, implied_vocabulary, load, make, realtime_refusal, registered, resolve,
                       says_realtime)

__all__ = ["Backend", "NullBackend", "GROUP", "Registered", "RobotError", "SimError", "implied_vocabulary",
           "load", "make", "realtime_refusal", "registered", "resolve", "says_realtime"]
