"""The one exception type a user mistake raises; the CLI prints it as one line, exit 2."""


def one_line(text: str) -> str:
    """`text` with its line breaks shown as " / ": an error is one line of the terminal."""
    return " / ".join(part.strip() for part in str(text).splitlines() if part.strip())


def exception_text(e: BaseException) -> str:
    """`KeyError: 'x'`, or the bare type where the exception has no message (GeneratorExit)."""
    text = str(e)
    return f"{type(e).__name__}: {text}" if text else type(e).__name__


class SceneError(ValueError):
    """Invalid scene input. `where` names the field (``lights[0].position``), the JSON path
    (``sdf.children[3].radius``) or the file position (``scene.py:12``)."""

    def __init__(self, message: str, where: str | None = None):
        self.where = where
        message = one_line(message)
        super().__init__(f"{one_line(where)}: {message}" if where else message)
