"""Writing result files safely: the checks and atomic writes every command shares.

A file or folder is written beside its target under a temporary name and renamed into
place, so a reader never sees half of it. Folders are made with mkdir's mode under the
process's umask (``UMASK``), as a plain ``mkdir`` would make them.
"""

import io
import os
import zipfile
from pathlib import Path

import numpy as np

from ffsm.systems.params import ParameterError

#: the process's umask, read once at import (setting it is the only way to read it) and
#: restored: temporary folders are made by mkdtemp (mode 0700) and opened up to what it allows
UMASK = os.umask(0o022)
os.umask(UMASK)


def check_writable(out: Path, field: str = "out") -> None:
    """Raises ParameterError(field, ...) unless folder ``out`` can be created or replaced."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ParameterError(field, "must be a folder, not a file", str(out))
    probe_dir = out.resolve().parent
    while not probe_dir.exists():
        probe_dir = probe_dir.parent
    if (
        not probe_dir.is_dir()
        or not os.access(probe_dir, os.W_OK | os.X_OK)
        or (out.exists() and not os.access(out, os.W_OK))
    ):
        raise ParameterError(field, "folder cannot be written", str(out))


def atomic_write(path: Path, data: bytes | str) -> Path:
    """Writes ``data`` to ``path`` through a hidden temporary sibling renamed into place."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        tmp.write_bytes(data.encode() if isinstance(data, str) else data)
        tmp.replace(path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def save_npz(path: Path, arrays: dict) -> None:
    """Like ``np.savez`` but byte-for-byte reproducible (fixed zip timestamps)."""
    with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_STORED) as zf:
        for name, array in arrays.items():
            buf = io.BytesIO()
            np.lib.format.write_array(buf, np.asarray(array), allow_pickle=False)
            info = zipfile.ZipInfo(f"{name}.npy", date_time=(1980, 1, 1, 0, 0, 0))
            zf.writestr(info, buf.getvalue())


def json_default(value):
    """``json.dumps(default=...)`` for numpy values."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, np.bool_):
        return bool(value)
    raise TypeError(type(value))
