"""Every extra installs what its commands import: build the sdist and the wheel, check them with twine,
then install the wheel (not the tree) into a fresh virtual environment once per extra and run what that
extra promises, from a folder outside the clone.

    python .ci/install_check.py            # all five: none, zoo, bench, ray, standard
    python .ci/install_check.py zoo        # one

- none: the README's quick start (its first example), learn() cut to 300 steps;
- zoo: the README's zoo example, then ``python -m sb3_contcontrol.zoo`` train, enjoy, record_video and a
  two-trial ``-optimize``;
- bench: ``make demo``'s harness on a tiny grid, with its report (the benchmarks/ folder copied beside it:
  it is part of the clone, not of the wheel);
- ray: the harness's Ray backend on two runs;
- standard: the standard suite's harness on a Box2D task and a MuJoCo one, CAI beside rl-zoo3's SAC.

torch is installed first as the Makefile does (``constraints.txt``), so pip finds the CPU build on disk.
"""

import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXTRAS = ("none", "zoo", "bench", "ray", "standard")
STEPS = 300
# learn() cut short, as tests/test_docs.py does, so an example runs in seconds.
SHORT_LEARN = f"""
from sb3_contcontrol.common.off_policy import ThesisOffPolicyAlgorithm as _Base
_learn = _Base.learn
_Base.learn = lambda self, total_timesteps=0, *a, **k: _learn(self, min(total_timesteps, {STEPS}), *a, **k)
"""


class CheckFailed(Exception):
    pass


def run(command: list, cwd: Path, env: dict | None = None, log: list[str] | None = None) -> None:
    shown = " ".join(str(part) for part in command)
    (log if log is not None else []).append(f"  $ {shown}")
    if log is None:
        print(f"  $ {shown}", flush=True)
    result = subprocess.run([str(part) for part in command], cwd=cwd, env=env, capture_output=True, text=True)
    if result.returncode != 0:
        output = result.stdout[-3000:] + result.stderr[-6000:]
        raise CheckFailed(f"{output}\ninstall check failed: `{shown}` exited {result.returncode} (in {cwd})")


def readme_examples() -> list[str]:
    return re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), flags=re.S)


def build(out: Path) -> Path:
    run([sys.executable, "-m", "build", "--outdir", out, ROOT], cwd=out.parent)
    files = sorted(out.iterdir())
    run([sys.executable, "-m", "twine", "check", "--strict", *files], cwd=out.parent)
    (wheel,) = [path for path in files if path.suffix == ".whl"]
    return wheel


def environment(base: Path, extra: str, wheel: Path, log: list[str]) -> tuple[Path, dict]:
    venv = base / f"venv-{extra}"
    run([sys.executable, "-m", "venv", venv], cwd=base, log=log)
    python = venv / "bin" / "python"
    pip = [python, "-m", "pip", "install", "--quiet", "--no-compile", "-c", ROOT / "constraints.txt"]
    run([*pip, "torch==2.13.0"], cwd=base, log=log)
    run([*pip, str(wheel) if extra == "none" else f"{wheel}[{extra}]"], cwd=base, log=log)
    env = {key: value for key, value in os.environ.items() if key not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env.update(MPLBACKEND="Agg", PYTHONDONTWRITEBYTECODE="1")
    return python, env


def check(extra: str, python: Path, env: dict, work: Path, log: list[str]) -> None:
    examples = readme_examples()
    zoo = [python, "-m", "sb3_contcontrol.zoo"]
    task = ["--algo", "cai", "--env", "ThesisTracking-v0"]
    if extra == "none":
        (work / "quick_start.py").write_text(SHORT_LEARN + examples[0])
        run([python, "quick_start.py"], cwd=work, env=env, log=log)
    elif extra == "zoo":
        (work / "zoo_example.py").write_text(SHORT_LEARN + examples[1])
        run([python, "zoo_example.py"], cwd=work, env=env, log=log)
        run(
            [*zoo, "train", *task, "-n", STEPS, "--eval-freq", -1, "-f", "logs", "--seed", 0],
            cwd=work,
            env=env,
            log=log,
        )
        run([*zoo, "enjoy", *task, "-f", "logs", "-n", 100, "--no-render"], cwd=work, env=env, log=log)
        run([*zoo, "record_video", *task, "-f", "logs", "-n", 50], cwd=work, env=env, log=log)
        optimize = ["-optimize", "--n-trials", 2, "-n", 200, "--n-evaluations", 1, "--eval-episodes", 1]
        run(
            [*zoo, "train", *task, *optimize, "--no-optim-plots", "-f", "study", "--seed", 100],
            cwd=work,
            env=env,
            log=log,
        )
    else:
        shutil.copytree(ROOT / "benchmarks", work / "benchmarks", ignore=shutil.ignore_patterns("results", "studies"))
        harness = [python, "-m", "benchmarks.harness", "--suite", "quick", "--tasks", "ThesisTracking-v0"]
        harness += ["--steps", STEPS]
        if extra == "bench":
            run([*harness, "--methods", "CAI", "TD3", "--seeds", 1, "--results", "quick"], cwd=work, env=env, log=log)
            if not (work / "quick" / "report.md").exists():
                raise SystemExit("install check failed: the harness wrote no report.md")
        elif extra == "standard":  # a Box2D task and a MuJoCo one, beside rl-zoo3's SAC
            standard = [python, "-m", "benchmarks.harness", "--suite", "standard", "--steps", STEPS, "--seeds", 1]
            standard += ["--tasks", "LunarLanderContinuous-v3", "Hopper-v5", "--methods", "CAI", "SAC"]
            run([*standard, "--results", "standard"], cwd=work, env=env, log=log)
        else:
            ray = ["--methods", "CAI", "--seeds", 2, "--backend", "ray", "--no-report", "--results", "ray"]
            run([*harness, *ray], cwd=work, env=env, log=log)


def one_extra(base: Path, extra: str, wheel: Path) -> tuple[list[str], str | None]:
    """One extra's environment and checks: the commands run, and the failure (None: passed)."""
    log = [f"extra {extra}: a fresh environment with {wheel.name}"]
    try:
        python, env = environment(base, extra, wheel, log)
        work = base / f"work-{extra}"
        work.mkdir()
        check(extra, python, env, work, log)
    except CheckFailed as error:
        return log, f"extra {extra}: {error}"
    return log, None


def main(extras: list[str]) -> None:
    unknown = sorted(set(extras) - set(EXTRAS))
    if unknown:
        raise SystemExit(f"extras {unknown}: not known; known: {', '.join(EXTRAS)}")
    base = Path(tempfile.mkdtemp(prefix="install-check-"))
    try:
        start = time.perf_counter()
        print("build and twine check", flush=True)
        (base / "dist").mkdir()
        try:
            wheel = build(base / "dist")
        except CheckFailed as error:
            raise SystemExit(str(error)) from None
        # The extras two at a time (the machine's two cores), each in its own environment and folder.
        with ThreadPoolExecutor(max_workers=2) as pool:
            futures = {pool.submit(one_extra, base, extra, wheel): extra for extra in extras or EXTRAS}
            failures = []
            for future in futures:
                log, error = future.result()
                print("\n".join(log), flush=True)
                if error:
                    failures.append(error)
        if failures:
            raise SystemExit("\n".join(failures))
        print(f"install check passed ({', '.join(extras or EXTRAS)}) in {time.perf_counter() - start:.0f} s")
    finally:
        shutil.rmtree(base, ignore_errors=True)


if __name__ == "__main__":
    main(sys.argv[1:])
