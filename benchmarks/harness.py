"""The benchmark harness: every method of the thesis beside SB3's DDPG, TD3 (and SAC) and sb3-contrib's TQC.

    python -m benchmarks.harness --suite quick --results results/quick
    python -m benchmarks.harness --suite thesis --results results/thesis --seeds 10
    python -m benchmarks.harness --suite full --backend ray --address auto

Suites (``benchmarks.configs.SUITES``): ``quick`` (the seven methods with Gaussian exploration
in thesis mode and DDPG and TD3, on the thesis's three tasks, 3 seeds, 10,000 steps),
``thesis`` (both explorations and both modes, 10 seeds, each task's ``n_timesteps``) and
``full`` (also Pendulum-v1 and MountainCarContinuous-v0), and ``standard`` (Gymnasium's continuous-control
tasks, the seven variants in replay mode beside TD3, SAC and TQC with rl-zoo3's published entries, copied
in ``benchmarks/hyperparams/rl-zoo3/``). Hyperparameters come from the YAML files the package ships,
``sb3_contcontrol/hyperparams/`` (rl-zoo3's format), and are checked, by building every model once, before
any run starts.

Each run is one process at a time (``--jobs`` at once, the number of cores by default; torch
uses one thread per run), evaluated greedily every tenth (fifth in ``quick``) of its budget on
separate episodes, and recorded in ``RESULTS/runs.jsonl`` (``benchmarks.records``: one line a run,
the file rewritten atomically) when it ends; it logs to TensorBoard under ``RESULTS/tensorboard``
(not kept in the repository: the same command in another folder makes a run's logs again, bit for
bit). Running the same command again skips the runs already recorded, so a killed harness loses
only the runs in flight. A run that diverges (a NaN action or parameter) is recorded as failed with
its reason, and the others go on. At the end the report is written (``RESULTS/report.md``;
``python -m benchmarks.report RESULTS`` makes it again from the recorded runs).
"""

import argparse
import json
import os
import time
import uuid
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.atomic import write_json
from benchmarks.configs import TASKS, TUNING_EPISODES, ConfigError, RunSpec, build_grid
from benchmarks.models import divergence_check, make_model, validate
from benchmarks.records import by_id, load_runs, save_run

# ---- one run ------------------------------------------------------------------------------


def execute_run(spec: RunSpec, results: str, sitting: str) -> dict[str, Any]:
    """Train and score one run; returns its record. Runs in a worker process (or a Ray task)."""
    import torch as th
    from stable_baselines3.common.callbacks import CallbackList

    from benchmarks.scoring import PeriodicEvaluation, speed_probe

    th.set_num_threads(1)
    probe_before = speed_probe()
    record: dict[str, Any] = {
        "run_id": spec.run_id,
        "fingerprint": spec.fingerprint(),
        "method": spec.method,
        "label": spec.label,
        "exploration": spec.exploration,
        "mode": spec.mode,
        "task": spec.task,
        "seed": spec.seed,
        "steps": spec.steps,
        "config_file": spec.config_file,
        "hyperparams": json.loads(json.dumps(spec.hyperparams, default=str)),
        "sitting": sitting,
        "failed": None,
    }
    start = time.perf_counter()
    if spec.point is not None or spec.final_episodes is not None or spec.eval_seed != TUNING_EPISODES:
        record.update(
            point=spec.point,
            eval_seed=spec.eval_seed,
            eval_episodes=spec.eval_episodes,
            final_episodes=spec.final_episodes,
        )
    evaluation = PeriodicEvaluation(
        spec.task,
        eval_every=spec.eval_every,
        n_episodes=spec.eval_episodes,
        seed=spec.eval_seed,
        final_episodes=spec.final_episodes,
        total_steps=spec.steps,
    )
    model = None
    try:
        model = make_model(spec, tensorboard_log=str(Path(results) / "tensorboard"))  # the zoo adds the task
        model.learn(
            spec.steps,
            callback=CallbackList([divergence_check(), evaluation]),
            tb_log_name=spec.label.replace(" ", "__") + f"__seed{spec.seed}",
        )
        if not all(bool(th.isfinite(p).all()) for p in model.policy.parameters()):
            raise FloatingPointError("non-finite network parameters at the end of the run")
    except (ValueError, FloatingPointError, RuntimeError) as error:
        at = model.num_timesteps if model is not None else 0
        record["failed"] = f"{type(error).__name__} at step {at}: {error}"
    seconds = time.perf_counter() - start
    final = evaluation.history[-1][2] if evaluation.history and record["failed"] is None else []
    solved_at = TASKS[spec.task].solved_at
    train_seconds = max(seconds - evaluation.seconds, 1e-9)
    record.update(
        final_scores=final,
        final_score=float(np.mean(final)) if final else None,
        solved=bool(final) and solved_at is not None and min(final) >= solved_at,
        curve=evaluation.curve(),
        train_cpu_seconds=evaluation.cpu_seconds[-1] if evaluation.cpu_seconds else None,
        seconds=seconds,
        train_seconds=train_seconds,
        steps_per_second=(model.num_timesteps / train_seconds) if model is not None else None,
        probe_cpu_seconds=[probe_before, speed_probe()],
    )
    return record


# ---- the grid ----------------------------------------------------------------------------


def finished(runs: dict[str, dict[str, Any]], spec: RunSpec) -> bool:
    """Whether the run is already recorded (``runs``: the folder's records by run id), with the same configuration."""
    return runs.get(spec.run_id, {}).get("fingerprint") == spec.fingerprint()


def write_references(
    results: Path, tasks: Iterable[str], episodes: int = 10, seed: int = TUNING_EPISODES, bounds: bool = False
) -> None:
    """The reference controllers' scores, once per task, on the episodes the runs are scored on: ``episodes``
    seeded from ``seed``. ``bounds``: also the best controllers (planned pursuit, detour pursuit), which the
    protocols normalise by; the suites keep the spec's two (random; greedy pursuit or LQR)."""
    from benchmarks.scoring import evaluate, reference_policies

    path = results / "references.json"
    references = json.loads(path.read_text()) if path.exists() else {}
    for task in tasks:
        if task not in references:
            references[task] = {
                name: float(np.mean(evaluate(policy, task, n_episodes=episodes, seed=seed)))
                for name, policy in reference_policies(task, bounds).items()
            }
    write_json(path, references)


def check_machine_speed(results: Path, max_slowdown: float | None) -> None:
    """Refuse to add runs on a machine much slower than the one the saved runs had.

    A run's CPU-seconds grow when the cores run slower, so runs made at different speeds would not
    compare on the compute axis. ``speed_probe`` is measured now (the faster of two readings) and
    set against the median of the saved runs' probes; nothing is checked when no saved run has one.

    :param results: the results folder
    :param max_slowdown: the largest ratio accepted; 0 or None: no check
    """
    from benchmarks.report import run_probe
    from benchmarks.scoring import speed_probe

    if max_slowdown is None or max_slowdown == 0:
        return
    if not max_slowdown >= 1:
        raise ConfigError(f"max_slowdown={max_slowdown!r}: expected a ratio >= 1, or 0 for no check")
    saved = [probe for probe in map(run_probe, load_runs(results)) if probe is not None]
    if not saved:
        return
    reference, now = float(np.median(saved)), min(speed_probe(), speed_probe())
    if now > max_slowdown * reference:
        raise ConfigError(
            f"the machine runs {now / reference:.1f} times slower than when the {len(saved)} saved runs in "
            f"{results} were made (speed_probe {now:.3f} s against their median {reference:.3f} s), over "
            f"max_slowdown={max_slowdown:g}: new runs' CPU-seconds would not compare with theirs. Wait for "
            "the machine, or pass --max-slowdown 0 to run anyway."
        )


def _local(todo: list[RunSpec], results: Path, sitting: str, jobs: int, done: Callable[[dict], None]) -> None:
    if jobs == 1:
        for spec in todo:
            done(execute_run(spec, str(results), sitting))
        return
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(execute_run, spec, str(results), sitting) for spec in todo]
        try:
            for future in as_completed(futures):
                done(future.result())
        except BaseException:
            for future in futures:
                future.cancel()
            raise


def _ray(todo: list[RunSpec], results: Path, sitting: str, jobs: int, address: str | None, done: Callable) -> None:
    try:
        import ray
    except ImportError as error:
        raise ConfigError("--backend ray needs Ray: pip install 'sb3-contcontrol[ray]'") from error
    started_here = not ray.is_initialized()
    if started_here:
        # Workers import this harness by name: give them the repository on their path.
        root = str(Path(__file__).resolve().parent.parent)
        python_path = os.pathsep.join(filter(None, [root, os.environ.get("PYTHONPATH")]))
        ray.init(
            address=address,
            num_cpus=None if address else jobs,
            include_dashboard=False,
            log_to_driver=False,
            runtime_env={"env_vars": {"PYTHONPATH": python_path}},
        )
    remote = ray.remote(num_cpus=1, max_retries=0)(execute_run)
    try:
        pending = [remote.remote(spec, str(results), sitting) for spec in todo]
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            done(ray.get(ready[0]))
    finally:
        if started_here:
            ray.shutdown()


def run_grid(
    specs: list[RunSpec],
    results: Path,
    jobs: int | None = None,
    backend: str = "local",
    address: str | None = None,
    progress: bool = True,
    max_slowdown: float | None = None,
) -> list[RunSpec]:
    """Run what is not yet written; returns the runs that were done now. ``max_slowdown``: see
    :func:`check_machine_speed` (the command line checks at 1.5 by default)."""
    from tqdm import tqdm

    if backend not in ("local", "ray"):
        raise ConfigError(f"backend={backend!r}: expected 'local' or 'ray'")
    jobs = jobs or os.cpu_count() or 1
    recorded = by_id(results)
    todo = [spec for spec in specs if not finished(recorded, spec)]
    if todo:
        check_machine_speed(results, max_slowdown)
    validate(todo)
    write_references(results, sorted({spec.task for spec in specs}))
    sitting = f"{time.strftime('%Y%m%dT%H%M%S')}-{uuid.uuid4().hex[:6]}"
    bar = tqdm(total=len(specs), initial=len(specs) - len(todo), unit="run", disable=not progress, smoothing=0.1)

    def done(record: dict) -> None:
        save_run(results, record)
        bar.update(1)
        if record["failed"]:
            bar.write(f"{record['run_id']}: failed: {record['failed']}")

    try:
        if backend == "ray":
            _ray(todo, results, sitting, jobs, address, done)
        else:
            _local(todo, results, sitting, jobs, done)
    finally:
        bar.close()
    return todo


def _slowdown(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if value != 0 and not value >= 1:
        raise argparse.ArgumentTypeError(f"{text!r}: expected a ratio >= 1, or 0 for no check")
    return value


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--suite", default="quick", help="quick, thesis or full")
    parser.add_argument("--results", type=Path, default=None, help="results folder (default: results/SUITE)")
    parser.add_argument("--seeds", type=int, default=None, help="seeds 0..N-1 (default: the suite's)")
    parser.add_argument("--methods", nargs="+", default=None, help="a subset of the suite's methods and baselines")
    parser.add_argument("--tasks", nargs="+", default=None, help="a subset of the suite's tasks")
    parser.add_argument("--steps", type=int, default=None, help="the budget of every run (default: the suite's)")
    parser.add_argument(
        "--modes", nargs="+", default=None, help="the thesis methods' modes: thesis and/or replay (baselines stay)"
    )
    parser.add_argument("--jobs", type=int, default=None, help="runs at once (default: the number of cores)")
    parser.add_argument("--backend", default="local", choices=["local", "ray"])
    parser.add_argument("--address", default=None, help="Ray cluster address (default: start a local Ray)")
    parser.add_argument("--no-report", action="store_true", help="do not write the report at the end")
    parser.add_argument(
        "--max-slowdown",
        type=_slowdown,
        default=1.5,
        help="refuse to start when speed_probe reads over this many times the saved runs' median (0: no check)",
    )
    args = parser.parse_args(argv)

    from benchmarks.report import write_report

    try:
        specs = build_grid(args.suite, args.seeds, args.methods, args.tasks, args.steps, args.modes)
        results = args.results or Path("results") / args.suite
        start = time.perf_counter()
        ran = run_grid(specs, results, args.jobs, args.backend, args.address, max_slowdown=args.max_slowdown)
    except ConfigError as error:
        parser.exit(2, f"error: {error}\n")
    elapsed = time.perf_counter() - start
    print(f"{len(ran)} runs done now, {len(specs) - len(ran)} were already in {results}; {elapsed:.0f} s")
    if not args.no_report:
        report = write_report(results)
        print(f"report: {report}")


if __name__ == "__main__":
    main()
