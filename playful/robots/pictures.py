"""The pictures a robot gives (``frame()`` for ``--record``, ``head_camera()`` for the web view
and the video's inset), checked before they are encoded.

A robot is user code: whatever its drawing method raises, or a picture that is not an
H x W x 3 ``uint8`` array, is a :class:`PictureError` that says what was wrong, so that the
video or the page's camera stops with one line while the run goes on.
"""

from __future__ import annotations

from typing import Any, Callable

from ..importing import error_text
from .errors import RobotError


class PictureError(Exception):
    """A robot's picture could not be had: what went wrong, in words."""


def picture_problem(image: Any) -> str | None:
    """What ``image`` is, when it is not a picture (an H x W x 3 ``uint8`` array); None if it is."""
    shape, dtype = getattr(image, "shape", None), getattr(image, "dtype", None)
    if not isinstance(shape, tuple) or dtype is None:
        return f"a {type(image).__name__}, not an H x W x 3 uint8 array"
    if len(shape) != 3 or shape[2] != 3 or str(dtype) != "uint8" or 0 in shape:
        dimensions = " x ".join(str(n) for n in shape) or "0-dimensional"
        return f"a {dimensions} {dtype} array, not H x W x 3 uint8"
    return None


def robot_picture(draw: Callable[..., Any], what: str, *args: Any, **kwargs: Any) -> Any:
    """The picture ``draw(*args, **kwargs)`` gives (None: no picture now); a :class:`PictureError`
    naming ``what`` (e.g. ``frame()``) when it raises or gives something that is not a picture."""
    try:
        image = draw(*args, **kwargs)
    except RobotError as exc:  # said for the user already (no OpenGL, a picture too large)
        raise PictureError(str(exc)) from None
    except KeyboardInterrupt:  # Ctrl-C (or a signal that stops the run) is not the robot's fault
        raise
    except BaseException as exc:  # noqa: B036 - the robot is user code: whatever it raises
        raise PictureError(f"the robot's {what} raised {error_text(exc)}") from None
    if image is None:
        return None
    problem = picture_problem(image)
    if problem is not None:
        raise PictureError(f"the robot's {what} gave {problem}")
    return image
