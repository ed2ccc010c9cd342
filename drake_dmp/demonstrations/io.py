"""Reading and writing demonstrations (CSV, NPZ, ROS bags) and rollouts (CSV).

CSV format (what the CLI reads and writes): one header row; ``t`` in seconds; position
columns named ``x``, ``y``, ``z`` (any non-empty subset); optionally the orientation as the four
columns ``qw, qx, qy, qz``.  Columns may come in any order in the file; positions are stored in
x, y, z order.  Blank lines and lines starting with ``#`` are skipped.

NPZ keys: ``t``, ``positions``, ``position_columns`` (strings), ``orientations`` (T, 3, 3) or
``quaternions`` (T, 4, w first), and optionally ``name``.

ROS bags are read with ``rosbags`` (see :mod:`.bags`).  Every writer here is atomic: the data go
to a temporary file next to the target, which replaces the target only when complete, so a
failure never leaves a partial file behind.
"""

from __future__ import annotations

import csv
import io
import zipfile
from pathlib import Path

import numpy as np

from ..errors import DemonstrationError, field_error
from ..fileio import atomic_output
from .types import AXES, Demonstration

QUAT_COLUMNS = ("qw", "qx", "qy", "qz")
VEL_COLUMNS = ("vx", "vy", "vz")
OMEGA_COLUMNS = ("wx", "wy", "wz")
NPZ_KEYS = ("t", "positions", "position_columns", "orientations", "quaternions", "name")
BAG_SUFFIXES = (".bag", ".db3", ".mcap")


def _write_rows(path, header, columns) -> None:
    data = np.column_stack(columns)
    with atomic_output(path) as f:
        f.write(",".join(header) + "\n")
        for row in data.tolist():
            f.write(",".join(repr(v) for v in row) + "\n")  # shortest round-trip text


# --- CSV -------------------------------------------------------------------------------------
def _parse_cells(rows, header) -> np.ndarray:
    values = np.empty((len(rows), len(header)))
    for k, (line, row) in enumerate(rows):
        if len(row) != len(header):
            raise field_error(DemonstrationError, f"line {line}", len(row),
                              f"has a different number of fields than the header ({len(header)})")
        for j, cell in enumerate(row):
            try:
                values[k, j] = float(cell)
            except ValueError:
                raise field_error(DemonstrationError, f"{header[j]}[{k}]", cell, f"line {line}: not a number") from None
    return values


def _read_csv(path: Path) -> Demonstration:
    try:
        with open(path, newline="", encoding="utf-8") as f:
            text = f.read()
    except UnicodeDecodeError as exc:
        raise field_error(DemonstrationError, "file", str(path),
                          f"not a UTF-8 text CSV file ({exc.reason} at byte {exc.start})") from None
    if "\x00" in text:  # a binary file that happens to decode
        raise field_error(DemonstrationError, "file", str(path),
                          f"not a text CSV file (NUL byte at character {text.index(chr(0))})")
    try:
        rows = [(i + 1, r) for i, r in enumerate(csv.reader(io.StringIO(text, newline="")))
                if r and any(c.strip() for c in r) and not r[0].lstrip().startswith("#")]
    except csv.Error as exc:
        raise field_error(DemonstrationError, "file", str(path), f"not a CSV file ({exc})") from None
    if not rows:
        raise field_error(DemonstrationError, "header", str(path), "the CSV file is empty")
    _, header = rows[0]
    header = [h.strip() for h in header]
    known = ("t", *AXES, *QUAT_COLUMNS)
    for h in header:
        if h not in known:
            raise field_error(DemonstrationError, "column", h, f"unknown CSV column; expected t, x, y, z, {', '.join(QUAT_COLUMNS)}")
        if header.count(h) > 1:
            raise field_error(DemonstrationError, "column", h, "appears more than once in the header")
    if "t" not in header:
        raise field_error(DemonstrationError, "column", "t", "missing: the time column is required")
    quat = [c for c in QUAT_COLUMNS if c in header]
    if quat and len(quat) != 4:
        missing = next(c for c in QUAT_COLUMNS if c not in header)
        raise field_error(DemonstrationError, "column", missing, "missing: an orientation needs all of qw, qx, qy, qz")
    pos = [c for c in AXES if c in header]
    if not pos and not quat:
        raise field_error(DemonstrationError, "column", "x", "missing: no position (x, y, z) or orientation (qw..qz) columns")
    try:  # fast path; on failure the loop below names the offending line and column
        values = np.array([r for _, r in rows[1:]], dtype=float).reshape(len(rows) - 1, len(header))
    except ValueError:
        values = _parse_cells(rows[1:], header)
    bad = np.argwhere(~np.isfinite(values))
    if bad.size:
        k, j = bad[0]
        raise field_error(DemonstrationError, f"{header[j]}[{k}]", float(values[k, j]), "values must be finite (no NaN/inf)")
    col = {h: values[:, j] for j, h in enumerate(header)}
    positions = np.column_stack([col[c] for c in pos]) if pos else None
    quats = np.column_stack([col[c] for c in QUAT_COLUMNS]) if quat else None
    return Demonstration.from_quaternions(col["t"], positions, quats, pos or None, name=path.stem)


def _write_csv(demo: Demonstration, path: Path) -> None:
    header, columns = ["t"], [demo.t]
    if demo.positions is not None:
        header += list(demo.position_columns)
        columns.append(demo.positions)
    if demo.orientations is not None:
        header += list(QUAT_COLUMNS)
        columns.append(demo.quaternions)
    _write_rows(path, header, columns)


# --- NPZ -------------------------------------------------------------------------------------
def _read_npz(path: Path) -> Demonstration:
    # np.load guesses the format from the first bytes and takes anything else for a pickle, so a
    # file that is not a zip archive at all would be reported as "pickled (object) data"
    if path.is_file() and not zipfile.is_zipfile(path):
        raise field_error(DemonstrationError, "file", str(path), "not a valid .npz file (not a zip archive)")
    try:
        with np.load(path, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
    except ValueError as exc:
        if "pickle" in str(exc):  # inside a real archive: an object array (pickles are never read)
            raise field_error(DemonstrationError, "file", str(path), "not a valid .npz demonstration: it holds "
                              "pickled Python objects; save numeric arrays only") from None
        raise field_error(DemonstrationError, "file", str(path), f"not a valid .npz file ({exc})") from None
    except (zipfile.BadZipFile, OSError, EOFError) as exc:
        raise field_error(DemonstrationError, "file", str(path), f"not a valid .npz file ({exc})") from None
    for k in data:
        if k not in NPZ_KEYS:
            raise field_error(DemonstrationError, "key", k, f"unknown NPZ key; expected {', '.join(NPZ_KEYS)}")
    if "t" not in data:
        raise field_error(DemonstrationError, "key", "t", "missing: the NPZ archive needs times")
    if "orientations" in data and "quaternions" in data:
        raise field_error(DemonstrationError, "key", "quaternions", "give orientations or quaternions, not both")
    columns = data.get("position_columns")
    columns = None if columns is None else [str(c) for c in np.atleast_1d(columns)]
    name = str(data["name"]) if "name" in data else path.stem
    if "quaternions" in data:
        return Demonstration.from_quaternions(data["t"], data.get("positions"), data["quaternions"], columns, name)
    return Demonstration(data["t"], data.get("positions"), data.get("orientations"), columns, name)


def _write_npz(demo: Demonstration, path: Path) -> None:
    arrays = {"t": demo.t, "name": np.array(demo.name)}
    if demo.positions is not None:
        arrays["positions"] = demo.positions
        arrays["position_columns"] = np.array(demo.position_columns)
    if demo.orientations is not None:
        arrays["orientations"] = demo.orientations
    with atomic_output(path, "wb") as f:
        np.savez(f, **arrays)


# --- dispatch --------------------------------------------------------------------------------
def load_demonstration(path, topic: str | None = None) -> Demonstration:
    """Read a demonstration from ``.csv``, ``.npz`` or a ROS bag (``.bag``, ROS 2 folder, ``.db3``, ``.mcap``).

    Parameters
    ----------
    path : str or Path
        The file (formats in the module doc).
    topic : str, optional
        The ``geometry_msgs/PoseStamped`` topic of a bag that holds several.

    Returns
    -------
    Demonstration
    """
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"demonstration file not found: {path}")
    suffix = path.suffix.lower()
    if path.is_dir() or suffix in BAG_SUFFIXES:
        from .bags import read_pose_bag

        return read_pose_bag(path, topic)
    if topic is not None:
        raise field_error(DemonstrationError, "topic", topic, f"only bags have topics, not {path.name}")
    if suffix == ".csv":
        return _read_csv(path)
    if suffix == ".npz":
        return _read_npz(path)
    raise field_error(DemonstrationError, "path", str(path), "unknown demonstration format; use .csv, .npz or a ROS bag")


def save_demonstration(demo: Demonstration, path) -> Path:
    """Write ``demo`` as ``.csv`` (quaternion columns for orientations) or ``.npz``, atomically.

    Parameters
    ----------
    demo : Demonstration
    path : str or Path
        Ending in ``.csv`` or ``.npz``.

    Returns
    -------
    Path
        ``path``.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".csv":
        _write_csv(demo, path)
    elif suffix == ".npz":
        _write_npz(demo, path)
    else:
        raise field_error(DemonstrationError, "path", str(path), "demonstrations are saved as .csv or .npz")
    return path


def write_rollout_csv(path, trajectory) -> Path:
    """Write a rollout: ``t``, positions, ``vx..`` for them, and ``qw..qz``, ``wx..wz`` when oriented."""
    path = Path(path)
    header, columns = ["t"], [np.asarray(trajectory.t, dtype=float)]
    if trajectory.positions is not None:
        names = tuple(trajectory.position_columns)
        header += list(names) + [VEL_COLUMNS[AXES.index(c)] for c in names]
        columns += [np.asarray(trajectory.positions), np.asarray(trajectory.velocities)]
    if trajectory.orientations is not None:
        header += list(QUAT_COLUMNS) + list(OMEGA_COLUMNS)
        columns += [np.asarray(trajectory.quaternions), np.asarray(trajectory.angular_velocities)]
    _write_rows(path, header, columns)
    return path
