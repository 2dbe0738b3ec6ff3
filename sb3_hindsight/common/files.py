"""
Files that appear complete or not at all: each is written under a hidden temporary name beside it and renamed into
place. A temporary name records the process that owns it, so that one a dead process left behind can be told from
one being written (:func:`is_stale_temporary`).
"""

from __future__ import annotations

import os
import socket
import uuid
from pathlib import Path


def temp_sibling(path: Path, kind: str = "tmp") -> Path:
    """
    :param path: a file or folder
    :param kind: ``"tmp"`` (being written) or ``"old"`` (being replaced)
    :return: a hidden sibling name that records which process owns it, ``.<kind>-<name>-<host>-<pid>-<random>``
    """
    return path.parent / f".{kind}-{path.name}-{socket.gethostname()}-{os.getpid()}-{uuid.uuid4().hex[:8]}"


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def is_stale_temporary(path: Path) -> bool:
    """
    :param path: a file or folder
    :return: whether ``path`` is named by :func:`temp_sibling` for a process of this host that has ended
    """
    parts = path.name.rsplit("-", 2)
    return (
        len(parts) == 3
        and parts[0].endswith(f"-{socket.gethostname()}")
        and parts[1].isdigit()
        and not _pid_alive(int(parts[1]))
    )


def write_atomic(path: Path, data: bytes | str) -> None:
    """
    Write a file atomically: into a :func:`temp_sibling`, then renamed over ``path``.

    :param path: the file
    :param data: its contents (text is written as UTF-8)
    """
    tmp = temp_sibling(path)
    tmp.write_bytes(data.encode() if isinstance(data, str) else data)
    os.replace(tmp, path)
