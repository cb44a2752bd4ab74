"""The store and encode stages of an animation, in a process of their own.

Why a process and not threads beside the renderer: moderngl holds Python's GIL through every GL
call, a frame's readback included, so a thread that compresses PNGs or feeds the encoder waits
out each frame the renderer draws, and the stages take turns instead of overlapping (at 1080p on
an H200: 67 frames/s rendered alone, 73 encoded alone, 38 end to end). A child process has a GIL
of its own.

    parent (renders)                          child (sink.main, its own Python)
      put(n, key, pixels) -> a free slot        copies the slot out, frees it, and runs the
      of shared memory, then a line on          store stage (PNG compression on threads, the
      the child's stdin                         frame log) and the encode stage, in frame order
      finish(keep) <- the output and the        closes the encoder (keep) or removes its
      number of frames written                  temporary file, then says so

Frames cross in a shared, unnamed memory file (an RGBA slot each, QUEUE_FRAMES of them: the
renderer reads the GL image straight into a free one, see buffer()); when no slot
is free a frame waits in the parent's memory (up to BACKLOG_BYTES), so the render goes on while
the child's Python starts (about half a second) or the encoder catches up. Messages are JSON
lines on two pipes. The child is a new Python started
with subprocess, not multiprocessing, so a user's script that calls animate at its top level
is never imported a second time. It ignores Ctrl-C (the parent's stop comes as `end`), and a
parent that dies closes the child's stdin: the child then removes its partial output and exits,
keeping the frames it stored.
"""

from __future__ import annotations

import json
import mmap
import os
import select
import signal
import subprocess
import sys
import tempfile
import threading
from collections import deque
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from ..scene.errors import SceneError

QUEUE_FRAMES = 4   # frames on their way between two stages
STORE_THREADS = max(1, min(4, (os.cpu_count() or 1) - 1))   # PNG compressions at once
BACKLOG_BYTES = 256 << 20   # frames that may wait in the renderer's memory for a slot


def store_and_encode(items, store, encoder, encoded, freed, failed):
    """The store and encode stages over `items` ((n, key, pixels or None, slot) in frame order;
    pixels None: a frame of an earlier run): each new frame's PNG and log line, and every frame
    into the encoder, in order. Calls encoded(n) after each frame the encoder took, freed(slot)
    once a frame's pixels are copied out of its slot, and failed(error) at the first error
    (the rest is drained, never blocking the producer). Returns that error or None."""
    import queue

    to_encode: queue.Queue = queue.Queue(QUEUE_FRAMES)
    errors: list[BaseException] = []

    def fail(e):
        if not errors:
            failed(e)
        errors.append(e)

    def encode_stage():
        while (item := to_encode.get()) is not None:
            if errors:
                continue
            try:
                encoder.add(*item)
                encoded(item[0])
            except BaseException as e:
                fail(e)

    thread = threading.Thread(target=encode_stage, name="sdfray-encode", daemon=True)
    thread.start()
    # PNGs are compressed (or, for frames of an earlier run the encoder needs, decoded) on a
    # few threads at once (zlib lets go of the GIL): at 1080p one thread is slower than the GPU
    # and the encoder. Files, log lines and the encoder still go in frame order.
    pending: deque = deque()   # (n, key, pixels, future): oldest first
    from .frames import png_encode

    with ThreadPoolExecutor(STORE_THREADS, thread_name_prefix="sdfray-png") as pool:
        def hand_on():
            n, key, pixels, job = pending.popleft()
            if pixels is None:   # a frame from an earlier run
                pixels = job.result() if job is not None else None
            else:
                store.write_png(n, key, job.result())
            to_encode.put((n, pixels))

        for n, key, pixels, slot in items:
            if errors:
                if slot is not None:
                    freed(slot)
                continue   # drain, so that the producer never blocks
            try:
                if pixels is None:
                    job = pool.submit(store.read, n) if encoder.needs_pixels else None
                else:
                    pixels = np.array(pixels)   # out of the slot, which goes back at once
                    freed(slot)
                    job = pool.submit(png_encode, pixels)
                pending.append((n, key, pixels, job))
                while len(pending) > STORE_THREADS:
                    hand_on()
            except BaseException as e:
                fail(e)
        try:
            while pending and not errors:
                hand_on()
        except BaseException as e:
            fail(e)
    to_encode.put(None)
    thread.join()
    return errors[0] if errors else None


class FrameSink:
    """The child process that stores and encodes the frames the parent renders (see the
    module's docstring). `encoder`: ("video", output, width, height, fps, preset, crf),
    ("gif", output, fps) or ("sequence",); `encoded(count)` is called as frames are encoded."""

    def __init__(self, folder, pattern: str, encoder: tuple, width: int, height: int,
                 encoded=lambda count: None):
        self.frame_bytes = width * height * 4   # RGBA: what the GL read-back writes
        self.shape = (height, width, 4)
        self.encoded = encoded
        shm = "/dev/shm" if os.path.isdir("/dev/shm") else None
        self._memory = tempfile.TemporaryFile(dir=shm, prefix="sdfray-frames-")
        self._memory.truncate(QUEUE_FRAMES * self.frame_bytes)
        self._map = mmap.mmap(self._memory.fileno(), QUEUE_FRAMES * self.frame_bytes)
        self.free = deque(range(QUEUE_FRAMES))
        reply_r, reply_w = os.pipe()
        spec = {"folder": str(folder), "pattern": pattern, "encoder": list(encoder),
                "width": width, "height": height, "slots": QUEUE_FRAMES,
                "memory_fd": self._memory.fileno(), "reply_fd": reply_w}
        # the same sdfray as this process's, installed or not
        root = str(Path(__file__).resolve().parents[2])
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(
            [root] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]))
        self.proc = subprocess.Popen(
            [sys.executable, "-c", "import sys; from sdfray.animate.sink import main; "
             "sys.exit(main(sys.argv[1]))", json.dumps(spec)],
            stdin=subprocess.PIPE, pass_fds=(self._memory.fileno(), reply_w), env=env,
            preexec_fn=_ignore_ctrl_c if os.name == "posix" else None)
        os.close(reply_w)
        self._reply_fd, self._partial = reply_r, b""
        self.error: BaseException | None = None
        self.result: dict | None = None   # the child's last word: {"closed": output, "frames"}
        self.closed = False
        self.backlog: deque = deque()   # (n, key, pixels, bytes held): not yet sent
        self.lent: tuple | None = None   # (slot, its memory) handed out by buffer()
        self.backlog_bytes = 0

    def buffer(self) -> np.ndarray | None:
        """Where to read the next frame back into: a free slot's memory, RGBA (h, w, 4)
        uint8, or None when no slot is free. put() of pixels inside it copies nothing."""
        self._replies_ready(block=False)
        self._hand_on(block=False)
        if self.lent is None and self.free and not self.backlog and self.error is None:
            slot = self.free.popleft()
            self.lent = (slot, self._slot(slot))
        return None if self.lent is None else self.lent[1]

    def _slot(self, slot: int) -> np.ndarray:
        return np.frombuffer(self._map, np.uint8, self.frame_bytes,
                             slot * self.frame_bytes).reshape(self.shape)

    def put(self, n: int, key: str, pixels) -> None:
        """Hand frame n on (pixels None: a frame of an earlier run, from the frame folder).
        When no slot is free, the frame waits in memory (up to BACKLOG_BYTES of them), so the
        render goes on while the child's Python starts or the encoder catches up. Raises the
        child's error, if it had one."""
        if self.lent is not None:
            slot, view = self.lent
            self.lent = None
            if pixels is not None and np.may_share_memory(pixels, view):
                # read back into the slot: nothing to copy (buffer() lends only when no
                # frame is waiting, so the order holds)
                self._send({"n": n, "key": key, "slot": slot})
                if self.error is not None:
                    raise self.error
                return
            self.free.appendleft(slot)
        self._replies_ready(block=False)
        self._hand_on(block=False)
        held = 0
        if pixels is not None and (self.backlog or not self.free):
            pixels = np.array(pixels)   # a copy: the caller's buffer is its own again
            held = pixels.nbytes
        self.backlog.append((n, key, pixels, held))
        self.backlog_bytes += held
        self._hand_on(block=False)
        while self.backlog_bytes > BACKLOG_BYTES and self.error is None:
            self._replies_ready(block=True)
            self._hand_on(block=False)
        if self.error is not None:
            raise self.error

    def _hand_on(self, block: bool) -> None:
        """Send the waiting frames, in order, while slots are free (block: every one)."""
        while self.backlog and self.error is None:
            n, key, pixels, held = self.backlog[0]
            slot = None
            if pixels is not None:
                if not self.free:
                    if not block:
                        return
                    self._replies_ready(block=True)
                    continue
                slot = self.free.popleft()
                self._slot(slot)[:, :, :3] = pixels
            self.backlog.popleft()
            self.backlog_bytes -= held
            self._send({"n": n, "key": key, "slot": slot})

    def finish(self, keep: bool = True) -> tuple[Path | None, int]:
        """Wait for every frame handed on to be stored and encoded; close the output (keep) or
        remove it. (output or None, frames in it); raises the child's error, if it had one."""
        if self.closed:
            return None, 0
        self._hand_on(block=True)
        self.closed = True
        try:
            self._send({"end": True, "keep": keep})
            self.proc.stdin.close()
        except OSError:   # the child has gone: its error (or its exit status) says why
            pass
        while self.result is None and self._replies_ready(block=True):
            pass
        self.proc.wait()
        self._release()
        if self.error is not None:
            raise self.error
        out = self.result["closed"]
        return (Path(out) if out else None), self.result["frames"]

    def abort(self) -> None:
        """Stop now: the output is left as it was (the frames stored stay)."""
        if not self.closed:
            self.closed = True
            try:
                self.proc.stdin.close()   # the child removes its partial output and exits
            except OSError:
                pass
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._release()

    # ---- the pipes ----

    def _send(self, message: dict) -> None:
        self.proc.stdin.write((json.dumps(message) + "\n").encode())
        self.proc.stdin.flush()

    def _replies_ready(self, block: bool) -> bool:
        """Read and act on the replies that have come (block: wait for at least one). False
        when the child has gone."""
        if not block and not select.select([self._reply_fd], [], [], 0)[0]:
            return True
        data = os.read(self._reply_fd, 1 << 16)
        if not data:
            code = self.proc.wait()
            if self.error is None and self.result is None:
                self.error = RuntimeError(f"the frame writer stopped (exit status {code})")
            return False
        *lines, self._partial = (self._partial + data).split(b"\n")
        for line in lines:
            reply = json.loads(line)
            if "free" in reply:
                self.free.append(reply["free"])
            elif "encoded" in reply:
                self.encoded(reply["encoded"])
            elif "error" in reply and self.error is None:
                self.error = _error_from(reply["error"])
            elif "closed" in reply:
                self.result = reply
        return True

    def _release(self) -> None:
        if self._reply_fd is not None:
            os.close(self._reply_fd)
            self._reply_fd = None
        for f in (self._map, self._memory):
            try:
                f.close()
            except (OSError, BufferError, ValueError):
                pass


def _ignore_ctrl_c():
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _error_to(e: BaseException) -> dict:
    if isinstance(e, SceneError):
        return {"type": "SceneError", "message": str(e)}
    if isinstance(e, OSError):
        return {"type": "OSError", "errno": e.errno, "strerror": e.strerror,
                "filename": None if e.filename is None else str(e.filename),
                "message": str(e)}
    return {"type": type(e).__name__, "message": str(e)}


def _error_from(d: dict) -> BaseException:
    if d["type"] == "SceneError":
        return SceneError(d["message"])
    if d["type"] == "OSError" and d.get("errno") is not None:
        return OSError(d["errno"], d["strerror"], d["filename"])
    return RuntimeError(f"the frame writer failed: {d['type']}: {d['message']}")


def make_encoder(spec: list, store):
    from .encoders import GifEncoder, SequenceWriter, VideoEncoder

    kind, *args = spec
    if kind == "video":
        output, width, height, fps, preset, crf = args
        return VideoEncoder(output, width, height, fps, preset=preset, crf=crf)
    if kind == "gif":
        output, fps = args
        return GifEncoder(output, store, fps)
    return SequenceWriter(store)


def main(spec_json: str) -> int:
    """The child: store and encode what the parent sends (see the module's docstring)."""
    from .frames import FrameStore

    spec = json.loads(spec_json)
    replies = os.fdopen(spec["reply_fd"], "w", buffering=1)
    lock = threading.Lock()   # replies come from the encoder's thread too

    def reply(message):
        with lock:
            try:
                replies.write(json.dumps(message) + "\n")
            except OSError:   # the parent has gone: the frames are still stored
                pass

    w, h, slots = spec["width"], spec["height"], spec["slots"]
    size = w * h * 4   # RGBA slots: the GL read-back's own layout
    memory = mmap.mmap(spec["memory_fd"], slots * size)
    store = FrameStore(spec["folder"], spec["pattern"])
    ended = {"keep": False}

    def items():
        for line in sys.stdin.buffer:
            message = json.loads(line)
            if "end" in message:
                ended["keep"] = message["keep"]
                return
            slot = message["slot"]
            pixels = None if slot is None else \
                np.frombuffer(memory, np.uint8, size, slot * size).reshape(h, w, 4)[:, :, :3]
            yield message["n"], message["key"], pixels, slot
        # stdin closed without `end`: the parent has gone or aborted

    try:
        encoder = make_encoder(spec["encoder"], store)
    except BaseException as e:
        reply({"error": _error_to(e)})
        for _ in items():   # free no slot: the parent stops at its first put
            pass
        reply({"closed": None, "frames": 0})
        return 0
    error = store_and_encode(items(), store, encoder,
                             encoded=lambda n: reply({"encoded": n}),
                             freed=lambda slot: reply({"free": slot}),
                             failed=lambda e: reply({"error": _error_to(e)}))
    store.close()
    output = None
    if error is None and ended["keep"]:
        try:
            output = encoder.close()
        except BaseException as e:
            reply({"error": _error_to(e)})
            error = e
    if error is not None or not ended["keep"]:
        encoder.abort()
    reply({"closed": None if output is None else str(output), "frames": encoder.frames})
    return 0
