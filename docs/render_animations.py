"""Render the README's animated GIFs: each example in examples/chapter/animated/ names its
command in its docstring (`sdfray animate ... -o NAME.gif ...`); this runs exactly that
command, writing docs/images/animated-NAME.gif (frames kept in a temporary folder).

    python docs/render_animations.py
"""

from __future__ import annotations

import ast
import shlex
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def command_of(example: Path) -> list[str]:
    doc = ast.get_docstring(ast.parse(example.read_text()))
    text = doc.replace("\\\n", " ")
    line = next(ln.strip() for ln in text.splitlines() if ln.strip().startswith("sdfray animate"))
    return shlex.split(line)


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        for example in sorted((ROOT / "examples" / "chapter" / "animated").glob("*.py")):
            argv = command_of(example)
            out = argv[argv.index("-o") + 1]
            target = ROOT / "docs" / "images" / f"animated-{out}"
            argv[argv.index("-o") + 1] = str(target)
            argv += ["--frame-dir", str(Path(tmp) / example.stem)]
            print(" ".join(argv[:1] + [shlex.quote(a) for a in argv[1:]]), flush=True)
            subprocess.run([sys.executable, "-m", "sdfray", *argv[1:]], cwd=ROOT, check=True)


if __name__ == "__main__":
    main()
