"""The compatibility session: the package's tests that lean on SB3's internals, run against the oldest and
the newest versions its bounds allow, each in a fresh virtual environment.

    python .ci/compat.py                 # both
    python .ci/compat.py oldest

Each environment gets torch 2.13.0 (the build on this machine's disk: the only torch that has been run),
then the clone in editable mode with the ``zoo`` extra, pinned to the combination (``oldest``: every lower
bound of pyproject.toml; ``newest``: no pins, so pip takes the newest release inside the upper bounds).
The tests: thesis mode on SB3's own loop and the closed-form gradients
(tests/test_closed_form.py), save and load with the saved-model fixtures (tests/test_save_load.py), the
recorded fingerprints (tests/test_fingerprints.py) and the zoo (tests/test_zoo.py). It prints the versions
each environment got and the pytest summary; docs/reproducibility.md records the results.
"""

import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMBINATIONS = {
    "oldest": [
        "stable-baselines3==2.9.0",
        "sb3-contrib==2.9.0",
        "gymnasium==1.0.0",
        "numpy==2.0.2",
        "rl-zoo3==2.9.0",
        "optuna==4.0.0",
    ],
    "newest": [],
}
TESTS = ["tests/test_closed_form.py", "tests/test_save_load.py", "tests/test_fingerprints.py", "tests/test_zoo.py"]
SHOWN = ("stable_baselines3", "sb3_contrib", "gymnasium", "numpy", "rl_zoo3", "optuna", "torch")


def run(command: list, **kwargs) -> subprocess.CompletedProcess:
    print("  $ " + " ".join(map(str, command)), flush=True)
    return subprocess.run([str(part) for part in command], **kwargs)


def session(name: str, base: Path) -> bool:
    venv = base / f"venv-{name}"
    run([sys.executable, "-m", "venv", venv], check=True)
    python = venv / "bin" / "python"
    pip = [python, "-m", "pip", "install", "--quiet", "--no-compile"]
    run([*pip, "-c", ROOT / "constraints.txt", "torch==2.13.0"], check=True)
    pins = base / f"{name}.txt"
    pins.write_text("torch==2.13.0\n" + "".join(f"{pin}\n" for pin in COMBINATIONS[name]))
    installed = run([*pip, "-c", pins, "-e", f"{ROOT}[zoo]", "pytest>=7"])
    if installed.returncode != 0:
        print(f"{name}: the combination does not install", flush=True)
        return False
    versions = "; ".join(f"{module} {{{module}.__version__}}" for module in SHOWN)
    run([python, "-c", f"import {', '.join(SHOWN)}; print(f'{name}: {versions}')"], check=True)
    tests = run([python, "-m", "pytest", "-q", "-p", "no:cacheprovider", *TESTS], cwd=ROOT)
    return tests.returncode == 0


def main(names: list[str]) -> None:
    unknown = sorted(set(names) - set(COMBINATIONS))
    if unknown:
        raise SystemExit(f"combinations {unknown}: not known; known: {', '.join(COMBINATIONS)}")
    base = Path(tempfile.mkdtemp(prefix="compat-"))
    results = {}
    for name in names or list(COMBINATIONS):
        start = time.perf_counter()
        results[name] = session(name, base)
        print(f"{name}: {'passed' if results[name] else 'FAILED'} in {time.perf_counter() - start:.0f} s", flush=True)
    if not all(results.values()):
        raise SystemExit(1)


if __name__ == "__main__":
    main(sys.argv[1:])
