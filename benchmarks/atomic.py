"""Atomic writes for the benchmarks' outputs: a temporary file in the same folder, then a rename,
so a reader (or a harness started again after a kill) never sees half a file."""

import json
import os
import secrets
from collections.abc import Callable
from pathlib import Path
from typing import Any


def _create_temporary(path: Path) -> str:
    """A new, empty file beside ``path`` under a name no other writer holds. It is created with mode 0o666,
    which the kernel narrows by the process's umask at that moment, so the file left behind gets the mode
    a plain open() would give it (mkstemp's would be private to its owner, and reading the umask means
    setting it, which races with other threads)."""
    while True:
        temporary = path.parent / f".{path.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp"
        try:
            os.close(os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
        except FileExistsError:
            continue
        return str(temporary)


def _write(path: Path, write: Callable[[str], None]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    temporary = _create_temporary(path)
    try:
        write(temporary)
        os.replace(temporary, path)
    finally:
        if os.path.exists(temporary):
            os.remove(temporary)


def write_bytes(path: Path, data: bytes) -> None:
    def write(temporary: str) -> None:
        with open(temporary, "wb") as stream:
            stream.write(data)
            stream.flush()
            os.fsync(stream.fileno())

    _write(path, write)


def write_text(path: Path, text: str) -> None:
    write_bytes(path, text.encode())


def write_json(path: Path, data: Any) -> None:
    write_text(path, json.dumps(data, indent=1))


def save_figure(figure: Any, path: Path) -> None:
    """Save a matplotlib figure (its format from ``path``'s suffix)."""
    _write(path, lambda temporary: figure.savefig(temporary, format=path.suffix.lstrip(".")))
