"""Writers of an animation's output, chosen by its extension:

  .mp4   H.264 (libx264), yuv420p, through PyAV (FFmpeg); width and height must be even
  .webm  VP9 (libvpx-vp9), yuv420p, through PyAV
  .gif   one palette for the whole film (Pillow's median cut over a sample of frames), looping
  frames/%05d.png   the frame folder itself: nothing to encode

Each writes to a temporary file beside the output and renames it when closed, so the output
is the old file or a complete new one (a film of the frames done, after Ctrl-C).
"""

from __future__ import annotations

import os
from fractions import Fraction
from pathlib import Path

import numpy as np

from ..scene.errors import SceneError

VIDEO = {".mp4": ("libx264", "mp4"), ".webm": ("libvpx-vp9", "webm")}
FORMATS = (".mp4", ".webm", ".gif")
#: libx264's preset and quality (crf: 0 lossless .. 51; 18 looks lossless to most eyes)
H264_PRESET = "medium"
H264_PRESETS = ("ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow",
                "slower", "veryslow", "placebo")
H264_CRF = 18
VP9_CRF = 30
#: each codec's crf range (FFmpeg's libx264 and libvpx-vp9 refuse others)
CRF_RANGE = {".mp4": (0, 51), ".webm": (0, 63)}


def check_encoder_options(kind: str, preset: str | None, crf) -> None:
    """The encoder's preset and crf for an output of `kind` ('.mp4', '.webm', '.gif', 'png'),
    checked before anything renders: FFmpeg would refuse them only when the film is written."""
    if preset is not None:
        if kind != ".mp4":
            raise SceneError(f"is libx264's, for .mp4 only (a {kind} output has none)",
                             "--encoder-preset")
        if preset not in H264_PRESETS:
            raise SceneError(f"unknown libx264 preset {preset!r} (use one of "
                             f"{', '.join(H264_PRESETS)})", "--encoder-preset")
    if crf is not None:
        if kind not in CRF_RANGE:
            raise SceneError(f"is for .mp4 and .webm only (a {kind} output has no quality "
                             "setting)", "--crf")
        lo, hi = CRF_RANGE[kind]
        if isinstance(crf, bool) or not isinstance(crf, (int, np.integer)) or not lo <= crf <= hi:
            codec = "H.264" if kind == ".mp4" else "VP9"
            raise SceneError(f"{codec}'s crf is a whole number from {lo} (lossless) to {hi}, "
                             f"got {crf!r}", "--crf")


def check_video_output(output: str, width: int, height: int) -> str:
    """The output's kind ('.mp4', '.webm', '.gif' or 'png'), checked before anything renders."""
    from .frames import sequence_pattern

    if sequence_pattern(output) is not None:
        return "png"
    ext = Path(output).suffix.lower()
    if ext not in FORMATS:
        raise SceneError(f"unknown video format {ext or '(no extension)'!r} (use .mp4, .webm, "
                         ".gif, or a PNG sequence like frames/%05d.png)", output)
    if ext in VIDEO:
        if width % 2 or height % 2:
            codec = "H.264" if ext == ".mp4" else "VP9"
            raise SceneError(f"{codec} in yuv420p needs an even width and height (colour is "
                             f"stored at half resolution), got {width}x{height}: try "
                             f"{width + width % 2}x{height + height % 2}", "--size")
        from importlib.util import find_spec

        if find_spec("av") is None:   # (the frame writer's process imports it)
            raise SceneError(f"writing {ext} needs PyAV: pip install av", output)
    return ext


def _temp(target: Path) -> Path:
    return target.with_name(f".{target.name}.{os.getpid()}.part{target.suffix}")


class VideoEncoder:
    """H.264 or VP9 through PyAV, frame by frame (the encoder runs while frames render)."""

    def __init__(self, output, width: int, height: int, fps: float, *,
                 preset: str | None = None, crf: int | None = None):
        import av

        self.target = Path(output)
        self.tmp = _temp(self.target)
        codec, fmt = VIDEO[self.target.suffix.lower()]
        self.container = av.open(str(self.tmp), mode="w", format=fmt)
        rate = Fraction(fps).limit_denominator(1001)
        self.stream = self.container.add_stream(codec, rate=rate)
        self.stream.width, self.stream.height = width, height
        self.stream.pix_fmt = "yuv420p"
        if codec == "libx264":
            self.stream.options = {"preset": preset or H264_PRESET,
                                   "crf": str(H264_CRF if crf is None else crf)}
        else:   # constant quality; 'good' with cpu-used 4: the usual speed/size balance
            self.stream.options = {"crf": str(VP9_CRF if crf is None else crf), "b": "0",
                                   "deadline": "good", "cpu-used": "4", "row-mt": "1"}
        self.frames = 0
        self._av = av

    needs_pixels = True

    def add(self, n: int, pixels: np.ndarray) -> None:
        frame = self._av.VideoFrame.from_ndarray(np.ascontiguousarray(pixels), format="rgb24")
        for packet in self.stream.encode(frame):
            self.container.mux(packet)
        self.frames += 1

    def close(self) -> Path | None:
        """Flush and rename into place; None (and nothing written) when no frame was added."""
        for packet in self.stream.encode():
            self.container.mux(packet)
        self.container.close()
        if not self.frames:
            self.tmp.unlink(missing_ok=True)
            return None
        os.replace(self.tmp, self.target)
        return self.target

    def abort(self) -> None:
        try:
            self.container.close()
        except Exception:   # a half-open container: the temporary file goes anyway
            pass
        self.tmp.unlink(missing_ok=True)


class GifEncoder:
    """A looping GIF with one palette for the whole film: no palette flicker between frames,
    and Pillow stores only what changed from frame to frame. Frames are read back from the
    frame folder when it closes (a GIF needs its palette before its first frame)."""

    needs_pixels = False

    def __init__(self, output, store, fps: float, *, colors: int = 256, sample: int = 12):
        self.target, self.store, self.fps = Path(output), store, fps
        self.colors, self.sample = colors, sample
        self.numbers: list[int] = []

    @property
    def frames(self) -> int:
        return len(self.numbers)

    def add(self, n: int, pixels=None) -> None:
        self.numbers.append(n)

    def close(self) -> Path | None:
        from PIL import Image

        if not self.numbers:
            return None
        picks = self.numbers[:: max(1, len(self.numbers) // self.sample)][: self.sample]
        strip = np.concatenate([self.store.read(n) for n in picks], axis=0)
        palette = Image.fromarray(strip).quantize(colors=self.colors,
                                                  method=Image.Quantize.MEDIANCUT)

        def frames():
            for n in self.numbers:
                yield Image.fromarray(self.store.read(n)).quantize(
                    palette=palette, dither=Image.Dither.NONE)

        seq = frames()
        first = next(seq)
        tmp = _temp(self.target)
        try:
            first.save(tmp, format="GIF", save_all=True, append_images=seq, loop=0,
                       duration=round(1000 / self.fps), optimize=False, disposal=1)
            os.replace(tmp, self.target)
        finally:
            tmp.unlink(missing_ok=True)
        return self.target

    def abort(self) -> None:
        pass


class SequenceWriter:
    """A PNG sequence: the frame folder is the output; nothing more to write."""

    needs_pixels = False

    def __init__(self, store):
        self.store, self.frames = store, 0

    def add(self, n: int, pixels=None) -> None:
        self.frames += 1

    def close(self) -> Path | None:
        return self.store.folder if self.frames else None

    def abort(self) -> None:
        pass
