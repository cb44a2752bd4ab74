"""The viewer's defences against slow, idle and too many clients, around uvicorn's HTTP/1.1
protocol (h11):

- a client has HEADER_TIMEOUT seconds to send a request's headers, from connecting or from the
  first byte after a keep-alive pause (uvicorn's own keep-alive timeout closes idle ones);
  a slowloris connection that trickles a header a minute is closed;
- at most MAX_CONNECTIONS open connections (pages' websockets included): one over the limit
  closes the oldest connection still sending its headers, or, when every one is a real page or
  request, the newcomer;
- out of file descriptors (accept() fails with EMFILE): the connections still sending headers
  are closed, so the existing pages keep being served, and the error is logged once per
  LOG_INTERVAL, not once per failed accept;
- uvicorn's per-request warnings ("Invalid HTTP request received.") are logged once per
  LOG_INTERVAL each: a flood of bad requests does not flood the terminal.
"""

from __future__ import annotations

import asyncio
import errno
import logging
import time

import h11
import uvicorn
from uvicorn.protocols.http.h11_impl import H11Protocol

log = logging.getLogger("sdfray.viewer")

HEADER_TIMEOUT = 10.0   # seconds to send a request's headers
MAX_CONNECTIONS = 256   # open connections, pages' websockets included
LOG_INTERVAL = 10.0     # seconds between two log lines of the same resource error
RESOURCE_ERRORS = (errno.EMFILE, errno.ENFILE, errno.ENOBUFS, errno.ENOMEM)


class OncePerInterval(logging.Filter):
    """Lets a message through once per `interval` seconds; counts the ones it held back and
    says how many with the next one."""

    def __init__(self, interval: float = LOG_INTERVAL):
        super().__init__()
        self.interval = interval
        self.last: dict[str, float] = {}
        self.held: dict[str, int] = {}

    def filter(self, record: logging.LogRecord) -> bool:
        key = str(record.msg)
        now = time.monotonic()
        if now - self.last.get(key, -self.interval) < self.interval:
            self.held[key] = self.held.get(key, 0) + 1
            return False
        self.last[key] = now
        held = self.held.pop(key, 0)
        if held:
            record.msg = f"{record.msg} ({held} more like it in the last {self.interval:g} s)"
        return True


_resource_log = OncePerInterval()


class GuardedH11Protocol(H11Protocol):
    """uvicorn's h11 protocol with a deadline for request headers and a connection limit."""

    def connection_made(self, transport) -> None:
        super().connection_made(transport)
        self.opened = time.monotonic()
        self.header_timer: asyncio.TimerHandle | None = None
        self._arm()
        if len(self.connections) > MAX_CONNECTIONS:
            _make_room(self.connections, self)

    def _arm(self) -> None:
        self._disarm()
        self.header_timer = self.loop.call_later(HEADER_TIMEOUT, self._too_slow)

    def _disarm(self) -> None:
        if self.header_timer is not None:
            self.header_timer.cancel()
            self.header_timer = None

    @property
    def sending_headers(self) -> bool:
        return self.header_timer is not None

    def data_received(self, data: bytes) -> None:
        super().data_received(data)
        if self.conn.their_state is h11.IDLE:   # still no complete request: the clock runs
            if self.header_timer is None:       # (from the first byte after a keep-alive)
                self._arm()
        else:   # the headers are in (a request, or a websocket handed to its own protocol)
            self._disarm()

    def connection_lost(self, exc) -> None:
        self._disarm()
        super().connection_lost(exc)

    def _too_slow(self) -> None:
        self.header_timer = None
        if self.conn.their_state is h11.IDLE and not self.transport.is_closing():
            self.transport.close()


def _make_room(connections, newcomer) -> None:
    """Over the limit: close the oldest connection still sending headers, else the newcomer."""
    slow = [c for c in connections
            if isinstance(c, GuardedH11Protocol) and c is not newcomer and c.sending_headers]
    victim = min(slow, key=lambda c: c.opened) if slow else newcomer
    victim._disarm()
    victim.transport.close()
    log_once(logging.WARNING, f"connection limit ({MAX_CONNECTIONS}) reached: "
             + ("closing the oldest connections still sending headers" if slow
                else "refusing new connections"))


def log_once(level: int, message: str) -> None:
    """One line of the viewer's log, at most once per LOG_INTERVAL for the same message."""
    record = logging.makeLogRecord({"msg": message})
    if _resource_log.filter(record):
        log.log(level, "%s", record.msg)


def shed_slow(connections) -> int:
    """Close every connection still sending its headers; how many."""
    slow = [c for c in connections if isinstance(c, GuardedH11Protocol) and c.sending_headers]
    for c in slow:
        c._disarm()
        c.transport.close()
    return len(slow)


class GuardedServer(uvicorn.Server):
    """uvicorn.Server whose event loop handles running out of file descriptors (and memory
    for sockets) by shedding slow connections and logging once per interval."""

    async def serve(self, sockets=None) -> None:
        loop = asyncio.get_running_loop()
        loop.set_exception_handler(self._loop_error)
        quiet = OncePerInterval()
        for name in ("uvicorn.error", "websockets.server", "websockets.protocol"):
            logging.getLogger(name).addFilter(quiet)
        try:
            await super().serve(sockets)
        finally:
            for name in ("uvicorn.error", "websockets.server", "websockets.protocol"):
                logging.getLogger(name).removeFilter(quiet)

    def _loop_error(self, loop, context) -> None:
        exc = context.get("exception")
        if isinstance(exc, OSError) and exc.errno in RESOURCE_ERRORS:
            shed_slow(self.server_state.connections)
            log_once(logging.ERROR, f"cannot accept connections: {exc.strerror}; closed the "
                     f"connections still sending headers, serving the rest")
            return
        loop.default_exception_handler(context)
