"""Demonstrations from ROS bags: a ``geometry_msgs/PoseStamped`` topic, ROS 1 or ROS 2.

Read with the pure-Python ``rosbags`` library (no ROS installation needed): ROS 1 ``.bag``
files and ROS 2 bag folders (``metadata.yaml`` with ``.db3`` or ``.mcap`` storage); a ``.db3``
or ``.mcap`` file inside such a folder opens the folder.  The time of a sample is the message's
header stamp, relative to the first one (integer nanoseconds, so no precision is lost on epoch
times).  When every header stamp is zero (a publisher that never set it), the bag's record time
is used instead, with a warning.  Positions are ``pose.position`` (x, y, z), orientations
``pose.orientation`` (a quaternion, validated like any other).
"""

from __future__ import annotations

import logging
import sqlite3
import struct
from pathlib import Path

import numpy as np

from ..errors import DemonstrationError, DrakeDmpError, field_error
from .types import Demonstration

log = logging.getLogger(__name__)

POSE_STAMPED = "geometry_msgs/msg/PoseStamped"


def _bag_path(path: Path) -> Path:
    if path.is_file() and path.suffix.lower() in (".db3", ".mcap") and (path.parent / "metadata.yaml").exists():
        return path.parent
    if path.is_dir() and not (path / "metadata.yaml").exists():
        raise field_error(DemonstrationError, "path", str(path),
                          "a folder must be a ROS 2 bag (no metadata.yaml found)")
    return path


def _storage_errors() -> tuple[type[Exception], ...]:
    """The SQLite errors of a damaged ROS 2 ``.db3``: ``sqlite3``'s, and ``apsw``'s when rosbags uses it."""
    try:
        import apsw
    except ImportError:
        return (sqlite3.DatabaseError,)
    return (sqlite3.DatabaseError, apsw.Error)


def _is_pose_stamped(msgtype: str) -> bool:
    return msgtype.replace("/msg/", "/") == "geometry_msgs/PoseStamped"


def read_pose_bag(path, topic: str | None = None) -> Demonstration:
    """The poses of one PoseStamped topic of the bag at ``path`` as a :class:`Demonstration`."""
    try:
        from rosbags.highlevel import AnyReader, AnyReaderError
    except ImportError:  # pragma: no cover - rosbags is a runtime dependency
        raise field_error(DemonstrationError, "path", str(path), "reading bags needs the 'rosbags' package") from None
    path = _bag_path(Path(path))
    try:
        with AnyReader([path]) as reader:
            poses = sorted({c.topic for c in reader.connections if _is_pose_stamped(c.msgtype)})
            if not poses:
                found = sorted({f"{c.topic} ({c.msgtype})" for c in reader.connections}) or ["none"]
                raise field_error(DemonstrationError, "topic", topic,
                                  f"the bag has no geometry_msgs/PoseStamped topic; found {', '.join(found)}")
            if topic is None:
                if len(poses) > 1:
                    raise field_error(DemonstrationError, "topic", None,
                                      f"the bag has several PoseStamped topics, pick one with --topic: {', '.join(poses)}")
                topic = poses[0]
            elif topic not in poses:
                raise field_error(DemonstrationError, "topic", topic,
                                  f"not a PoseStamped topic of the bag; available: {', '.join(poses)}")
            connections = [c for c in reader.connections if c.topic == topic]
            stamps, records, values = [], [], []
            for conn, record_ns, raw in reader.messages(connections=connections):
                msg = reader.deserialize(raw, conn.msgtype)
                stamps.append(int(msg.header.stamp.sec) * 1_000_000_000 + int(msg.header.stamp.nanosec))
                records.append(int(record_ns))
                p, q = msg.pose.position, msg.pose.orientation
                values.append((p.x, p.y, p.z, q.w, q.x, q.y, q.z))
    except DrakeDmpError:
        raise
    except UnicodeDecodeError as exc:  # rosbags reads metadata.yaml as text without wrapping this
        raise field_error(DemonstrationError, "path", str(path),
                          f"not a readable ROS bag (a file is not UTF-8 text: {exc.reason} at byte {exc.start})") from None
    except (AnyReaderError, *_storage_errors(), struct.error, EOFError, IndexError, ValueError) as exc:
        # rosbags wraps most damage in AnyReaderError; a damaged SQLite page or message escapes it
        raise field_error(DemonstrationError, "path", str(path), f"not a readable ROS bag ({exc})") from None
    if not values:
        raise field_error(DemonstrationError, "topic", topic, "has no messages")
    ns = np.array(stamps, dtype=np.int64)
    if not ns.any():
        log.warning("%s: all header stamps of %s are zero; using the bag's record times", path, topic)
        ns = np.array(records, dtype=np.int64)
    t = (ns - ns[0]) * 1e-9
    v = np.array(values, dtype=float)
    return Demonstration.from_quaternions(t, v[:, :3], v[:, 3:], name=topic.strip("/").replace("/", "_"))
