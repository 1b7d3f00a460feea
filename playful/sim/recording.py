"""``--record FILE.mp4``: a headless third-person video of the run.

MP4 (H.264) goes through the ffmpeg executable that the ``imageio-ffmpeg`` wheel ships;
where no encoder is available, the same path with a ``.gif`` suffix is written instead
(Pillow), and the user is told. Each frame is the simulation's following camera
(``backend.frame``) with what the running leaves target marked (a ring around it: cyan for the
head's target, orange for the body's), an inset of the robot's head camera
(``backend.head_camera``) and a caption: engine time, the robot's state, the leaves running.
"""

from __future__ import annotations

import os
import stat
import sys
from pathlib import Path
from typing import Any

from ..extras import require

require("sim", "--record")

import numpy as np  # noqa: E402

from ..robots.pictures import PictureError, robot_picture  # noqa: E402

SUFFIXES = (".mp4", ".gif")  # what --record writes: MP4 (H.264), or a GIF
#: A mark is a ring around the target, facing the camera: it never covers the target, which keeps
#: its own colours (a translucent sphere around a red ball tinted it: inside the cyan and orange
#: ones it looked green), and nothing behind the target hides it. The gaze's ring is inside the
#: body's when both mark a point.
MARK_RGBA = {"gaze": (0.1, 0.85, 1.0, 1.0), "body": (1.0, 0.55, 0.1, 1.0)}
MARK_RADIUS = {"gaze": 0.08, "body": 0.11}  # m
MARK_WIDTH = 0.008   # m, the rings' thickness
MARK_SEGMENTS = 16   # capsules per ring
INSET_RATE = 12.5   # Hz: how often the head camera's inset is rendered
#: x264 at "veryfast" on one thread: half the encoder's CPU time of its default "medium" for
#: files of the same size (measured on these scenes); ffmpeg shares the machine with the run.
ENCODER_OPTIONS = ("-preset", "veryfast", "-threads", "1")


def targets(engine) -> list[tuple[tuple[float, float, float], str]]:
    """(world point, kind) of what the running leaves that move something target: a scheme's
    attribute named by the leaf's ``part`` parameter, else its ``position``, else its ``head``;
    kind ``gaze`` for a leaf holding the head, ``body`` otherwise."""
    out: list[tuple[tuple[float, float, float], str]] = []
    memory = getattr(engine, "memory", None)
    for leaf in getattr(engine, "running_order", ()):
        key = getattr(leaf.statement, "key", None)
        if key is None or not leaf.resources or memory is None:
            continue
        scheme = memory.pull(key)
        part = (leaf.params or {}).get("part") or ""
        point = getattr(scheme, part, None) if part else None
        point = point if point is not None else getattr(scheme, "position", None)
        point = point if point is not None else getattr(scheme, "head", None)
        try:
            point = tuple(float(v) for v in point[:3])
        except (TypeError, ValueError, IndexError):
            continue
        mark = (point, "gaze" if "head" in leaf.resources else "body")
        if mark not in out:
            out.append(mark)
    return out


def add_marks(scene, marks) -> None:
    """A ring around each marked point, facing the camera, added to a MuJoCo ``MjvScene`` after
    ``update_scene`` (drawn, not simulated)."""
    import mujoco

    eye = np.asarray(scene.camera[0].pos, dtype=float)
    angles = np.linspace(0.0, 2 * np.pi, MARK_SEGMENTS + 1)
    for point, kind in marks:
        centre = np.asarray(point, dtype=float)
        sight = centre - eye
        length = float(np.linalg.norm(sight))
        if length < 1e-9:
            continue
        across, up = _plane_facing(sight / length)
        ring = [centre + MARK_RADIUS[kind] * (np.cos(a) * across + np.sin(a) * up) for a in angles]
        rgba = np.asarray(MARK_RGBA[kind], dtype=np.float32)
        for start, end in zip(ring, ring[1:]):
            if scene.ngeom >= scene.maxgeom:
                return
            geom = scene.geoms[scene.ngeom]
            mujoco.mjv_initGeom(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, np.zeros(3), np.zeros(3), np.eye(3).reshape(9),
                                rgba)
            mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_CAPSULE, MARK_WIDTH, start, end)
            scene.ngeom += 1


def _plane_facing(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors spanning the plane square to ``axis`` (a unit vector)."""
    helper = np.array((0.0, 0.0, 1.0)) if abs(axis[2]) < 0.9 else np.array((1.0, 0.0, 0.0))
    across = np.cross(helper, axis)
    across /= np.linalg.norm(across)
    return across, np.cross(axis, across)


def paste_inset(frame: np.ndarray, inset: np.ndarray, margin: int = 8, border: int = 2) -> np.ndarray:
    """``frame`` with ``inset`` in its bottom-right corner, framed in white."""
    out = np.array(frame, copy=True)
    h, w = inset.shape[:2]
    y0, x0 = out.shape[0] - h - margin, out.shape[1] - w - margin
    if y0 - border < 0 or x0 - border < 0:
        return out
    out[y0 - border:y0 + h + border, x0 - border:x0 + w + border] = 255
    out[y0:y0 + h, x0:x0 + w] = inset[:, :, :3]
    return out


def suffix_problem(path: str | Path) -> str | None:
    """Why ``path`` cannot name a video (known before anything runs), or None."""
    suffix = Path(path).suffix
    if suffix.lower() in SUFFIXES:
        return None
    named = f"its suffix {suffix!r} is" if suffix else "it has no suffix, which is"
    return f"--record {path}: {named} not a video format; name a .mp4 (or .gif) file"


def encoder_problem(path: str | Path) -> str | None:
    """Why the encoder named by ``IMAGEIO_FFMPEG_EXE`` cannot write ``path``'s MP4, or None.

    The variable is the user's explicit choice (imageio-ffmpeg takes it untested), so a name
    that is no executable file is a mistake to say before the run, not a reason to write a GIF.
    """
    exe = os.environ.get("IMAGEIO_FFMPEG_EXE")
    if not exe or Path(path).suffix.lower() == ".gif":
        return None
    if not os.path.isfile(exe):
        why = "does not exist" if not os.path.lexists(exe) else "is not a regular file"
    elif not os.access(exe, os.X_OK):
        why = "is not executable"
    elif os.path.getsize(exe) == 0:
        why = "is empty"
    else:
        return None
    return (f"--record {path}: the MP4 encoder IMAGEIO_FFMPEG_EXE={exe} {why}; name an ffmpeg executable, "
            "unset the variable to use the one imageio-ffmpeg ships, or record a .gif")


def mp4_encoder() -> str | None:
    """The ffmpeg executable to encode MP4 with, or None."""
    try:
        import imageio_ffmpeg
    except ImportError:
        return None
    try:
        return imageio_ffmpeg.get_ffmpeg_exe()
    except Exception:  # no binary for this platform
        return None


def output_problem(path: str | Path) -> str | None:
    """Why a video cannot be written at ``path`` (known before the run), or None.

    A FIFO would block the run until something reads it, a socket or folder cannot be opened;
    a device is written as a file is (``/dev/null`` discards the video, ``/dev/full`` fails it
    during the run, which stops the video and not the run).
    """
    target = os.path.realpath(path)
    try:
        mode = os.stat(target).st_mode
    except FileNotFoundError:
        return None
    except OSError as exc:  # a link loop, a parent that is a file
        return exc.strerror or str(exc)
    for test, kind in ((stat.S_ISFIFO, "a FIFO"), (stat.S_ISSOCK, "a socket"), (stat.S_ISDIR, "a directory")):
        if test(mode):
            leads = f"it leads to {target}, {kind}" if target != os.path.abspath(path) else f"it is {kind}"
            return f"{leads}; a video is written to a file or a device"
    return None


def _refuse_blocking(path: Path) -> None:
    """An OSError when ``path`` is a FIFO, socket or folder (see :func:`output_problem`)."""
    problem = output_problem(path)
    if problem is not None:
        raise OSError(problem)


def video_size(size: tuple[int, int]) -> tuple[int, int]:
    """The (width, height) of a video asked as ``size``: whole macroblocks of 16 pixels."""
    return (size[0] // 16) * 16 or 16, (size[1] // 16) * 16 or 16


def first_frame(backend, size: tuple[int, int]) -> Any:
    """The robot's picture of the video's first frame, or None when it draws none; a
    :class:`~playful.robots.pictures.PictureError` says what was wrong with it, or with the head
    camera's inset drawn on it."""
    width, height = video_size(size)
    frame = _checked_frame(backend, width, height, ())
    if frame is not None:
        _inset(backend, width, height)
    return frame


def _inset(backend, width: int, height: int) -> Any:
    """The head camera's picture for a video of ``width`` x ``height`` (None: no inset)."""
    return robot_picture(backend.head_camera, "head_camera()", width // 4, height // 4)


def _checked_frame(backend, width: int, height: int, marks) -> Any:
    frame = robot_picture(backend.frame, "frame()", width, height, marks=marks)
    if frame is not None and frame.shape[:2] != (height, width):
        raise PictureError(f"the robot's frame() gave a {frame.shape[1]} x {frame.shape[0]} picture, "
                           f"not the {width} x {height} asked for")
    return frame


class Recorder:
    """Frames of the robot (:meth:`add`) encoded into ``path``; :meth:`close` finishes the file.

    A robot whose ``frame()`` or ``head_camera()`` raises or gives something that is not a
    picture of the size asked for stops the video there (one line on ``stderr``; the frames
    before it are kept); an encoder that dies fails it. Neither stops the run."""

    def __init__(self, path: str | Path, size: tuple[int, int] = (640, 480), fps: float = 25.0,
                 stderr=None, caption: bool = True) -> None:
        self.requested = Path(path)
        self.width, self.height = video_size(size)
        self.fps = float(fps)
        self.caption = caption
        self.stderr = stderr or sys.stderr
        self.frames = 0
        self.failed = False  # writing failed: no more frames (the run goes on)
        self.stopped = False  # the robot's picture was wrong: no more frames, those written kept
        self._writer = None
        self._gif: list[Any] = []
        self._font = None
        self._inset: np.ndarray | None = None
        # The head camera's inset is rendered at about 12 Hz and kept between (without shadows a
        # render costs a sixth of a frame's; a head sweeping at full speed turns 7 degrees meanwhile).
        self.inset_every = max(1, round(self.fps / INSET_RATE))
        exe = mp4_encoder() if self.requested.suffix.lower() != ".gif" else None
        if exe is not None:
            import imageio_ffmpeg

            self.path = self.requested
            self.format = "mp4"
            with open(self.path, "wb"):  # an unwritable place is an OSError now, not a dead encoder later
                pass
            self._writer = imageio_ffmpeg.write_frames(
                str(self.path), (self.width, self.height), fps=self.fps, codec="libx264", quality=7,
                pix_fmt_in="rgb24", pix_fmt_out="yuv420p", macro_block_size=16, ffmpeg_log_level="error",
                output_params=["-movflags", "+faststart", *ENCODER_OPTIONS])
            self._writer.send(None)
        else:
            self.path = self.requested.with_suffix(".gif")
            self.format = "gif"
            _refuse_blocking(self.path)
            if self.requested.suffix.lower() != ".gif":
                print(f"playful: no MP4 encoder (install imageio-ffmpeg); writing {self.path} instead",
                      file=self.stderr)
            self.gif_every = max(1, round(self.fps / 10))  # GIFs at about 10 frames per second

    def add(self, backend, engine, t: float, final: bool = False) -> None:
        if self.failed or self.stopped:
            return
        try:
            frame = _checked_frame(backend, self.width, self.height, () if final else targets(engine))
            if frame is None:
                return
            if final or self._inset is None or self.frames % self.inset_every == 0:
                self._inset = _inset(backend, self.width, self.height)
        except PictureError as exc:
            self.stopped = True
            print(f"playful: recording to {self.path} stopped at t = {t:.2f} s: {exc}", file=self.stderr)
            return
        if self._inset is not None:
            frame = paste_inset(frame, self._inset)
        if self.caption:
            frame = self._captioned(frame, backend, engine, t, final)
        self.frames += 1
        if self._writer is not None:
            try:
                self._writer.send(np.ascontiguousarray(frame))  # written from its buffer, not copied
            except (StopIteration, OSError) as exc:  # the encoder died (disk full, killed): keep running
                writer, self._writer = self._writer, None
                self._fail("stopped: the video encoder failed", exc)
                try:
                    writer.close()
                except Exception:  # noqa: BLE001 - it is dead already
                    pass
        elif (self.frames - 1) % self.gif_every == 0:
            from PIL import Image

            image = Image.fromarray(frame).convert("P", palette=Image.Palette.ADAPTIVE, colors=128)
            self._gif.append(image)

    def _captioned(self, frame: np.ndarray, backend, engine, t: float, final: bool) -> np.ndarray:
        try:
            from PIL import Image, ImageDraw, ImageFont
        except ImportError:
            return frame
        if self._font is None:
            try:
                self._font = ImageFont.load_default(size=max(12, self.height // 32))
            except TypeError:  # older Pillow
                self._font = ImageFont.load_default()
        robot = backend.robot
        running = []
        for leaf in getattr(engine, "running_order", ()):
            name = leaf.path.rsplit("/", 1)[-1]
            if name not in running:
                running.append(name)
        state = "safe posture (end of run)" if final else ", ".join(running) or "-"
        battery = getattr(robot, "battery", None)
        line1 = f"t = {t:5.1f} s" + (f"   battery {battery * 100:3.0f}%" if battery is not None else "")
        posture = getattr(robot, "posture", None)
        if posture:
            line1 += f"   {posture}"
        status = getattr(robot, "status", None)
        if status:
            line1 += f"   {status}"
        size = self._font.size if hasattr(self._font, "size") else 12
        # Drawn on the top rows only (the band and the text's descenders), not a copy of the frame.
        rows = min(frame.shape[0], 3 * size + 16)
        image = Image.fromarray(frame[:rows])
        draw = ImageDraw.Draw(image, "RGBA")
        draw.rectangle((0, 0, self.width, 2 * size + 14), fill=(0, 0, 0, 120))
        draw.text((8, 4), line1, fill=(255, 255, 255, 255), font=self._font)
        draw.text((8, size + 9), state, fill=(255, 235, 160, 255), font=self._font)
        out = np.array(frame)
        out[:rows] = np.asarray(image)
        return out

    def _fail(self, what: str, exc: BaseException) -> None:
        self.failed = True
        reason = getattr(exc, "strerror", None) or f"{type(exc).__name__} {exc}".strip().splitlines()[0]
        print(f"playful: recording to {self.path} {what} ({reason})", file=self.stderr)

    def close(self) -> None:
        """Finish the file; one that got no frame is removed (a header plays as nothing). A
        failure is reported (one line on ``stderr``), never raised."""
        if self._writer is not None:
            writer, self._writer = self._writer, None
            try:
                writer.close()
            except Exception as exc:  # noqa: BLE001 - ffmpeg failed at the end (disk full)
                self._fail("failed: the video encoder failed", exc)
            if self.frames == 0:
                self._remove_empty()
        elif self._gif:
            frames, self._gif = self._gif, []
            duration = int(round(1000 * self.gif_every / self.fps))
            try:
                frames[0].save(self.path, save_all=True, append_images=frames[1:], duration=duration,
                               loop=0, optimize=False)
            except OSError as exc:
                self._fail("failed", exc)

    def _remove_empty(self) -> None:
        """Remove the MP4 made for the frames that never came (a device, ``/dev/null``, is left)."""
        try:
            if stat.S_ISREG(os.stat(self.path).st_mode):
                os.unlink(self.path)
        except OSError:  # gone already, or not ours to remove: nothing worth saying
            pass

    @property
    def seconds(self) -> float:
        return self.frames / self.fps
