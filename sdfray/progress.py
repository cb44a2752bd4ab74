"""Progress bars for long work (renders, contact sheets, sweeps, benchmarks): one tqdm bar on
stderr with an ETA, drawn only where stderr is a terminal, so logs, pipes and tests stay clean.

    with progress_bar("rendering 3840x2160", 3840 * 2160, unit="px") as bar:
        render_scene(..., progress=fraction_callback(bar))    # progress(fraction) callbacks
    with progress_bar("sheet", len(tiles)) as bar:
        ...; bar.update()                                      # one step of work done

`sdfray -q` turns every bar off with set_enabled(False); enabled=False turns off one.
"""

from __future__ import annotations

import sys

from tqdm import tqdm

_enabled = True   # the process-wide switch (the CLI's -q)


def set_enabled(on: bool) -> None:
    """Turn every later bar on (still only on a terminal) or off."""
    global _enabled
    _enabled = bool(on)


def _is_terminal(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):   # no isatty, or a closed stream
        return False


def progress_bar(label: str, total: float, *, unit: str = "it", enabled: bool | None = None,
                 file=None) -> tqdm:
    """A tqdm bar of `total` steps on `file` (default: sys.stderr), drawn only when it is
    enabled (None: the process-wide setting) and `file` is a terminal; otherwise a bar that does
    nothing. Use it as a context manager, or call close()."""
    file = sys.stderr if file is None else file
    shown = (_enabled if enabled is None else enabled) and _is_terminal(file)
    return tqdm(total=total, desc=label, unit=unit, unit_scale=unit == "px", file=file,
                disable=not shown, leave=False, dynamic_ncols=True)


def fraction_callback(bar: tqdm):
    """A progress(fraction) callback (what render_scene, contact_sheet and sweep call) that
    moves `bar` to that fraction of its total."""

    def update(fraction: float) -> None:
        target = round(min(max(fraction, 0.0), 1.0) * bar.total)
        if target > bar.n:
            bar.update(target - bar.n)

    return update
