"""The one exception of bad input, in the bottom layer so that every layer raises it.

``ParameterError`` is a ``ValueError`` whose message is one line, ``field: what is allowed
(got ...)``; the ``ffsm`` command prints it and exits 2. ``ffsm.systems.params`` re-exports it.
"""

import numpy as np


class ParameterError(ValueError):
    """A bad parameter; ``str(err)`` is one line: ``field: what is allowed (got ...)``."""

    def __init__(self, field: str, allowed: str, got=None):
        self.field = field
        msg = f"{field}: {allowed}"
        if got is not None:
            msg += f" (got {_short(got)})"
        super().__init__(msg)


def _short(value) -> str:
    text = repr(value.tolist() if isinstance(value, np.ndarray) else value)
    return text if len(text) <= 80 else text[:77] + "..."
