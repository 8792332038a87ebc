"""Atomic writes for the benchmarks' outputs: a temporary file in the same folder, then a rename,
so a reader (or a harness started again after a kill) never sees half a file."""

import json
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

# The process's umask, read once (setting it is the only way to read it): the written file gets the mode a
# plain open() would give it, where mkstemp's temporary is private to its owner (0o600).
_UMASK = os.umask(0)
os.umask(_UMASK)


def _write(path: Path, write: Callable[[str], None]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(handle)
    try:
        os.chmod(temporary, 0o666 & ~_UMASK)
        write(temporary)
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


def write_text(path: Path, text: str) -> None:
    def write(temporary: str) -> None:
        with open(temporary, "w") as stream:
            stream.write(text)
            stream.flush()
            os.fsync(stream.fileno())

    _write(path, write)


def write_json(path: Path, data: Any) -> None:
    write_text(path, json.dumps(data, indent=1))


def save_figure(figure: Any, path: Path) -> None:
    """Save a matplotlib figure (its format from ``path``'s suffix)."""
    _write(path, lambda temporary: figure.savefig(temporary, format=path.suffix.lstrip(".")))
