"""Atomic file output, shared by every writer of the package (models, demonstrations, rollouts).

Data go to a temporary file beside the target, which replaces the target only once complete
(``os.replace``), so a failure never leaves a partial file and an existing file stays intact.
"""

from __future__ import annotations

import contextlib
import math
import os
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_output(path, mode: str = "w"):
    """Open a temporary file beside ``path``; on success it replaces ``path``, on error it vanishes.

    The file gets the permissions a plain ``open`` would give (``mkstemp`` alone makes it 0600).
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.chmod(tmp, 0o666 & ~_umask())
        with os.fdopen(fd, mode, **({"newline": ""} if "b" not in mode else {})) as f:
            yield f
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def plain(value):
    """``value`` with NumPy arrays/scalars turned into lists/Python numbers and non-finite floats
    into ``None``, ready for strict JSON (RFC 8259 has no NaN)."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if hasattr(value, "tolist"):  # numpy arrays and scalars
        return plain(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
