"""A results folder's run records: ``RESULTS/runs.jsonl``, one JSON line a run, sorted by run id.

The file is what the report, the compute axis and a resumed harness read, and what the repository
keeps of a suite (TensorBoard logs are written beside it, under ``RESULTS/tensorboard``, and are not
kept: a run repeats bit for bit, so running it again makes them). Every change rewrites the whole
file atomically (``benchmarks.atomic``) under a lock, so a killed harness leaves the file as it was
before the run in flight, and two harnesses adding runs to one folder do not lose each other's.
"""

import json
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from benchmarks.atomic import write_text

RUNS = "runs.jsonl"


def runs_file(results: Path) -> Path:
    return Path(results) / RUNS


def _order(run_id: str) -> tuple[str, ...]:
    return tuple(run_id.split("/"))  # task, then name: the order of the report's tables


@contextmanager
def _locked(results: Path) -> Iterator[None]:
    """An exclusive lock on the folder's runs (``fcntl``; where it is missing, as on Windows, none)."""
    try:
        import fcntl
    except ImportError:
        yield
        return
    Path(results).mkdir(parents=True, exist_ok=True)
    with open(Path(results) / ".runs.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def _read(results: Path) -> dict[str, dict[str, Any]]:
    path = runs_file(results)
    if not path.exists():
        return {}
    runs = {}
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        if line.strip():
            try:
                run = json.loads(line)
            except json.JSONDecodeError as error:
                raise ValueError(f"{path}, line {number}: not a JSON run record ({error})") from error
            runs[run["run_id"]] = run
    return runs


def _write(results: Path, runs: dict[str, dict[str, Any]]) -> None:
    lines = [json.dumps(runs[run_id]) for run_id in sorted(runs, key=_order)]
    write_text(runs_file(results), "".join(line + "\n" for line in lines))


def load_runs(results: Path) -> list[dict[str, Any]]:
    """Every run recorded in ``results``, in run-id order (task, then name)."""
    _pack_legacy(Path(results))
    runs = _read(results)
    return [runs[run_id] for run_id in sorted(runs, key=_order)]


def by_id(results: Path) -> dict[str, dict[str, Any]]:
    """The runs recorded in ``results``, by run id."""
    return {run["run_id"]: run for run in load_runs(results)}


def save_run(results: Path, record: dict[str, Any]) -> None:
    """Add a run, or replace the run with its id."""
    with _locked(results):
        runs = _read(results)
        runs[record["run_id"]] = record
        _write(results, runs)


def _pack_legacy(results: Path) -> None:
    """Move runs written one file each (``RESULTS/runs/TASK/NAME.json``, as the harness did up to
    version 0.1.0) into the folder's ``runs.jsonl``, so that a folder made then resumes and reports."""
    legacy = results / "runs"
    if not legacy.is_dir():
        return
    with _locked(results):
        runs = _read(results)
        paths = sorted(legacy.rglob("*.json"))
        for path in paths:
            run = json.loads(path.read_text())
            if "session" in run:  # the name one sitting of the harness had then
                run = {("sitting" if key == "session" else key): value for key, value in run.items()}
            runs.setdefault(run["run_id"], run)
        _write(results, runs)
        for path in paths:
            path.unlink()
        for folder in sorted(legacy.rglob("*"), reverse=True):
            if folder.is_dir() and not any(folder.iterdir()):
                folder.rmdir()
        if not any(legacy.iterdir()):
            legacy.rmdir()
