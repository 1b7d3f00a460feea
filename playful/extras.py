"""The optional parts of Playful and the extra that installs each.

A plain ``pip install playful-toolchain`` brings what ``playc`` needs, a run without a robot
and ``playful graph``. The rest comes with an extra:

- ``sim``: the MuJoCo simulations (``--robot nao``, ``--robot apollo``, ``--record``, ``--viewer``):
  mujoco, numpy, imageio-ffmpeg, pillow;
- ``web``: the web view (``playful run --web``, ``playful view``): aiohttp, pillow (the head
  camera's picture);
- ``zenoh``: memory shared over Zenoh (``--memory zenoh``, ``playful memory``,
  :mod:`playful.remote`): eclipse-zenoh;
- ``lsp``: ``playc lsp``, the language server: pygls, lsprotocol;
- ``dask``: ``playful sweep --dask ADDRESS``: dask.distributed;
- ``plot``: ``playful trace timeline``: matplotlib;
- ``verify``: ``playc verify``: the SAT solver, python-sat;
- ``naoqi``: ``--robot naoqi`` and ``playful sim naoqi``: libqi's binding, qi (Python 3.11 only);
- ``ros``: ``playful run --ros`` and ``playful ros``: rosbags (message types, CDR), xxhash,
  eclipse-zenoh (the transport);
- ``all``: all of them.

Where such a part starts, :func:`require` checks that its extra is installed, so a missing one
is a :class:`MissingExtra` that says what to install; ``playc`` and ``playful`` print it as one
line and exit 1.
"""

from __future__ import annotations

from importlib.util import find_spec

DISTRIBUTION = "playful-toolchain"

#: extra -> the modules that must be importable for its parts to work (checked by :func:`require`)
EXTRAS: dict[str, tuple[str, ...]] = {
    "sim": ("mujoco", "numpy"),
    "web": ("aiohttp",),
    "zenoh": ("zenoh",),
    "lsp": ("pygls", "lsprotocol"),
    "dask": ("dask", "distributed"),
    "plot": ("matplotlib",),
    "verify": ("pysat",),
    "naoqi": ("qi",),
    "ros": ("rosbags", "xxhash", "zenoh"),
}

#: top-level module -> the extra that installs it (also the modules that only make a part better:
#: without imageio-ffmpeg ``--record`` writes a GIF; without pillow it has no caption)
#: (a module two extras bring, zenoh, names the first of them)
MODULE_EXTRAS: dict[str, str] = {
    **{module: extra for extra, modules in reversed(EXTRAS.items()) for module in modules},
    "imageio_ffmpeg": "sim",
    "PIL": "sim",
}


class MissingExtra(ImportError):
    """A part of Playful needs an extra that is not installed; the message says how to install it.
    ``name`` is the missing module, ``extra`` the extra that brings it."""

    def __init__(self, message: str, *, extra: str = "", name: str | None = None) -> None:
        super().__init__(message, name=name)
        self.extra = extra


def install_hint(extra: str) -> str:
    """The command that installs ``extra``."""
    return f"pip install '{DISTRIBUTION}[{extra}]'"


def installed(module: str) -> bool:
    """Whether ``module`` can be imported (found on the path; not imported)."""
    try:
        return find_spec(module) is not None
    except (ImportError, ValueError):  # a parent package that is missing, or a broken spec
        return False


def require(extra: str, what: str) -> None:
    """Raise :class:`MissingExtra` unless every module of ``extra`` is installed; ``what`` names the
    part that needs it in the message (``"the nao simulation"``)."""
    for module in EXTRAS[extra]:
        if not installed(module):
            raise MissingExtra(f"{what} needs the '{extra}' extra: {install_hint(extra)}",
                               extra=extra, name=module)


def missing_extra(exc: ImportError) -> MissingExtra | None:
    """The :class:`MissingExtra` that an import failure amounts to when the missing module is one
    an extra brings (an import that no :func:`require` guarded); None for any other module."""
    if isinstance(exc, MissingExtra):
        return exc
    if not isinstance(exc, ModuleNotFoundError) or not exc.name:
        return None
    module = exc.name.partition(".")[0]
    extra = MODULE_EXTRAS.get(module)
    if extra is None:
        return None
    return MissingExtra(f"{module} is not installed; it comes with the '{extra}' extra: {install_hint(extra)}",
                        extra=extra, name=module)


__all__ = ["DISTRIBUTION", "EXTRAS", "MODULE_EXTRAS", "MissingExtra", "install_hint", "installed",
           "missing_extra", "require"]
