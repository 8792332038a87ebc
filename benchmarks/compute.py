"""The compute axis: each configuration's training CPU-seconds per step, all measured in one sitting.

    python -m benchmarks.compute --suite thesis --results benchmarks/results/thesis
    python -m benchmarks.compute --suite thesis --results benchmarks/results/thesis --tasks ThesisCartPole-v0

A suite's runs are made over many sittings, and a shared machine's speed can change between them
(``benchmarks.scoring.speed_probe`` measures it; the research record gives changes of several times on
one machine), so the CPU-seconds each run records compare two methods only when both were made at the
same speed. The training scores do not depend on it (a seed's run repeats its score to the last
digit), so the compute axis is
measured apart from them: for each task, every configuration of the suite on it (its method,
exploration, mode and settings, as the harness builds it) is built once and warmed up past its
``learning_starts``; then, in ``--rounds`` rounds, each configuration in turn trains ``--steps``
more steps, timed in process CPU-seconds. A configuration's cost is the median over rounds of its
time divided by the reference's (DDPG) in the same round, times the reference's median time:
a slow moment of the machine hits every configuration of a round alike.

The report (``benchmarks.report``) then puts a run's evaluation at step s at s times its
configuration's seconds per step on the compute axis (the learning curves against CPU-seconds, the
CPU-seconds to the level, the throughput table), and keeps the CPU-seconds the runs measured
beside them. The model behind it, a constant cost per step, holds for these methods: one update
of fixed-size networks per step (the steps before ``learning_starts``, without updates, are
counted at the same cost: at most 1% of a 100,000-step run). The measured-to-model ratio of each
run, in the report, shows where it does not.

Each task's measurement is written, with its date, commit and ``speed_probe`` readings, to
``RESULTS/compute.json`` (atomically) as soon as it is done; a task already there is kept unless
``--again`` is given, so an interrupted measurement resumes.
"""

import argparse
import json
import statistics as stats
import time
from pathlib import Path
from typing import Any

from benchmarks.atomic import write_json
from benchmarks.configs import ConfigError, RunSpec, build_grid
from benchmarks.models import divergence_check, make_model

REFERENCE = "DDPG"
FILE = "compute.json"
_clock = time.process_time  # this process's CPU-seconds (a test gives a clock of its own)


def commit() -> str:
    """The repository's commit, for the record of a measurement ("unknown" outside a git clone)."""
    import subprocess

    result = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=Path(__file__).parent
    )
    return result.stdout.strip() or "unknown"


def configurations(specs: list[RunSpec]) -> dict[str, dict[str, RunSpec]]:
    """One spec per (task, label): the first seed's."""
    chosen: dict[str, dict[str, RunSpec]] = {}
    for spec in sorted(specs, key=lambda spec: spec.seed):
        chosen.setdefault(spec.task, {}).setdefault(spec.label, spec)
    return chosen


def measure_task(
    specs: dict[str, RunSpec], steps: int, rounds: int, reference: str = REFERENCE, log: Any = print
) -> dict[str, Any]:
    """The CPU-seconds per training step of each configuration of one task (see the module's docstring).

    :param specs: the task's configurations by label; must include ``reference``
    :param steps: timed steps per configuration and round
    :param rounds: rounds; each configuration's figure is a median over them
    :param reference: the label the rounds' times are divided by
    :param log: called with a line after each round
    """
    import torch as th

    from benchmarks.scoring import speed_probe

    if reference not in specs:
        raise ConfigError(f"reference={reference!r}: not among the task's configurations {sorted(specs)}")
    if steps < 1 or rounds < 1:
        raise ConfigError(f"steps={steps}, rounds={rounds}: expected both >= 1")
    th.set_num_threads(1)
    probe_before = speed_probe()
    models = {}
    times: dict[str, list[float]] = {label: [] for label in specs}
    failed: dict[str, str] = {}
    for label, spec in specs.items():
        models[label] = model = make_model(spec, seed=spec.seed)
        warm_up = int(getattr(model, "learning_starts", 0) or 0) + 200  # past the random steps, into updates
        try:
            model.learn(warm_up, callback=divergence_check())
        except (ValueError, FloatingPointError, RuntimeError) as error:
            if label == reference:
                raise
            failed[label] = f"{type(error).__name__} in the warm-up: {error}"
    for round_index in range(rounds):
        order = list(specs) if round_index % 2 == 0 else list(reversed(specs))  # neither end always first
        for label in order:
            if label in failed:
                continue
            start = _clock()
            try:
                models[label].learn(steps, reset_num_timesteps=False, callback=divergence_check())
            except (ValueError, FloatingPointError, RuntimeError) as error:
                if label == reference:
                    raise
                failed[label] = f"{type(error).__name__} in round {round_index + 1}: {error}"
                continue
            times[label].append((_clock() - start) / steps)
        log(
            f"round {round_index + 1}: "
            + ", ".join(f"{label} {times[label][-1] * 1e3:.2f} ms" for label in specs if label not in failed)
        )
    for model in models.values():
        model.env.close()
    base = stats.median(times[reference])
    configs: dict[str, dict[str, Any]] = {}
    for label, values in times.items():
        if label in failed:  # a diverged configuration has no cost: the report leaves it off the axis
            configs[label] = {"failed": failed[label], "rounds": values}
            continue
        ratio = stats.median(value / ref for value, ref in zip(values, times[reference], strict=True))
        configs[label] = {"cpu_seconds_per_step": ratio * base, "ratio_to_reference": ratio, "rounds": values}
    return {
        "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "commit": commit(),
        "steps": steps,
        "rounds": rounds,
        "reference": reference,
        "probe_cpu_seconds": [probe_before, speed_probe()],
        "configurations": configs,
    }


def read(results: Path) -> dict[str, Any]:
    """``results/compute.json`` as written, ``{"tasks": {task: measurement}}`` (no tasks when absent)."""
    path = results / FILE
    data = json.loads(path.read_text()) if path.exists() else {}
    data.setdefault("tasks", {})
    return data


def per_step(data: dict[str, Any]) -> dict[str, dict[str, float]]:
    """``{task: {label: CPU-seconds per step}}`` from what :func:`read` returns; failed configurations left off."""
    return {
        task: {
            label: entry["cpu_seconds_per_step"]
            for label, entry in measured["configurations"].items()
            if "cpu_seconds_per_step" in entry
        }
        for task, measured in data["tasks"].items()
    }


def load(results: Path) -> dict[str, dict[str, float]]:
    """``{task: {label: CPU-seconds per step}}`` from ``results/compute.json`` (empty when absent)."""
    return per_step(read(results))


STEPS, ROUNDS = 500, 3  # the defaults: timed steps per configuration and round, and rounds


def measure(
    by_task: dict[str, dict[str, RunSpec]],
    results: Path,
    steps: int = STEPS,
    rounds: int = ROUNDS,
    again: bool = False,
    log: Any = print,
) -> Path:
    """Measure each task of ``by_task`` ({task: {label: spec}}, e.g. :func:`configurations`' answer) with
    :func:`measure_task` and write it to ``results/compute.json`` as soon as it is done; a task already in the
    file is kept unless ``again``. Returns the file's path."""
    if steps < 1 or rounds < 1:
        raise ConfigError(f"steps={steps}, rounds={rounds}: expected both >= 1")
    path = results / FILE
    data = read(results)
    for task, specs in by_task.items():
        if task in data["tasks"] and not again:
            log(f"{task}: already measured ({data['tasks'][task]['date']}); --again to measure it again")
            continue
        log(f"{task}: {len(specs)} configurations, {rounds} rounds of {steps} steps")
        data["tasks"][task] = measure_task(specs, steps, rounds, log=log)
        write_json(path, data)
    return path


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--suite", default="thesis", help="quick, thesis or full")
    parser.add_argument("--results", type=Path, required=True, help="the suite's results folder")
    parser.add_argument("--tasks", nargs="+", default=None, help="a subset of the suite's tasks")
    parser.add_argument(
        "--methods", nargs="+", default=None, help=f"a subset of the suite's methods (with {REFERENCE})"
    )
    parser.add_argument("--steps", type=int, default=STEPS, help="timed steps per configuration and round")
    parser.add_argument("--rounds", type=int, default=ROUNDS)
    parser.add_argument("--again", action="store_true", help="measure the tasks already in the file again")
    args = parser.parse_args(argv)
    try:
        methods = args.methods and sorted(set(args.methods) | {REFERENCE})
        by_task = configurations(build_grid(args.suite, methods=methods, tasks=args.tasks))
        path = measure(
            by_task, args.results, args.steps, args.rounds, args.again, log=lambda line: print(line, flush=True)
        )
    except ConfigError as error:
        parser.exit(2, f"error: {error}\n")
    print(path)


if __name__ == "__main__":
    main()
