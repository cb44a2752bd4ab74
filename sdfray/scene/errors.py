"""The one exception type a user mistake raises; the CLI prints it as one line, exit 2."""


class SceneError(ValueError):
    """Invalid scene input. `where` names the field (``lights[0].position``) or file position."""

    def __init__(self, message: str, where: str | None = None):
        self.where = where
        super().__init__(f"{where}: {message}" if where else message)
