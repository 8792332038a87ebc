"""The fair benchmark's protocols: each row chosen on tuning seeds and tuning episodes, then scored on
evaluation seeds 0-9 and on held-out episodes that no tuning has seen.

    python -m benchmarks.protocols as-ran --jobs 2                       # grid, choice, evaluation
    python -m benchmarks.protocols as-ran --stage grid --tasks ThesisCartPole-v0
    python -m benchmarks.protocols as-ran --stage choose                 # writes RESULTS/chosen.json
    python -m benchmarks.protocols tuned --jobs 2                        # studies, choice, evaluation
    python -m benchmarks.protocols tuned --stage cost                    # trials and runs: spent, to go
    python -m benchmarks.protocols as-ran --stage compute                # the compute axis, run alone
    python -m benchmarks.report benchmarks/results/as-ran                # the report of what is recorded

``as-ran``: the thesis's variants as the thesis ran them, with its own choices and none of this
project's (``benchmarks/hyperparams/as-ran/``: thesis mode, σ = 0.1 fixed or ε decaying from 1 to
0.01, constant rates, ADHDP's linear actor output, Interpolating Actors' eq. 3.7, Wire Fitting's
Q-learning target, one-step targets), beside SB3's DDPG and TD3. Every row gets a grid of the same
size, ``GRID_SIZE`` points (``GRIDS``): its rates and reward scale, or DDPG's and TD3's learning
rate and target rate. Each point is one run of the task's full budget on each tuning seed
(``TUNING_SEEDS``), scored greedily at its end on the tuning episodes (seeded from 10,000); the
point with the best mean is the row's choice (``RESULTS/chosen.json``). The chosen rows then run on
seeds 0-9, evaluated every tenth of the run on 20 held-out episodes and at the end on 100 (seeded
from 20,000), as are the reference controllers (``RESULTS/references.json``): random (0), the
best controller this project has (1: planned pursuit on the tracking tasks, the LQR controller on
the cart pole), greedy and detour pursuit as named rows.

``tuned``: the same rows, each chosen by an Optuna study of its own through rl-zoo3 with the same budget
for every row (``study_command``: ``TUNED_TRIALS`` trials, no pruning, nothing queued, the task's full
budget a trial, tuning seed 100 and the zoo's evaluation episodes), journals in
``benchmarks/studies/tuned/``; the best trial's values (``RESULTS/chosen.json``) are then evaluated as
above (DDPG's and TD3's minibatch is capped at ``TUNED_MAX_BATCH_SIZE``, SB3's default of 256, for this
machine's sake). Its stages are ``study``, ``choose`` and ``evaluate``. Stopped in its studies by Ctrl-C or SIGTERM,
it marks the trials it was running failed and packs the journals, so that ``benchmarks/studies/tuned/*.log.gz``
can be committed as they are; started again, it goes on from them.

Runs are the harness's (``benchmarks.harness.run_grid``): one process each, resumable, recorded in
``RESULTS/grid/runs.jsonl`` (the grid) and ``RESULTS/runs.jsonl`` (the evaluation). The tasks are
done one after the other, each to its evaluation, so a stopped command leaves whole tasks behind it.
The evaluation refuses to go on when the machine has become slower than when its saved runs were
made (``--max-slowdown``); the grid does not check, since only its scores are used.

The CPU-seconds the runs record are measured over many sittings, at whatever speed a shared machine
has in each; the protocol's compute axis (``--stage compute``, ``RESULTS/compute.json``) measures every
chosen row of a task in one sitting instead (``benchmarks.compute``), and the report and the
comparison use it where it exists. It is not part of ``all``: it is run on its own, on an idle
machine, once every row of the task is chosen.
"""

import argparse
import itertools
import json
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.atomic import write_json
from benchmarks.configs import (
    BASELINES,
    EVALUATION_SEEDS,
    GRID_SIZE,
    GRIDS,
    HELD_OUT_EPISODES,
    THESIS_METHODS,
    THESIS_TASKS,
    TUNING_EPISODES,
    ConfigError,
    RunSpec,
    config_path,
    grid_kind,
    select,
    zoo_algo,
)
from benchmarks.records import load_runs, runs_file
from sb3_contcontrol.zoo.config import load_yaml, policy_kwargs_text, shown

HYPERPARAMS = Path(__file__).parent / "hyperparams"
RESULTS = Path(__file__).parent / "results"
PROTOCOLS = ("as-ran", "tuned")
TUNING_SEEDS = (100,)
CURVE_EPISODES, FINAL_EPISODES, TUNING_EPISODE_COUNT = 20, 100, 10
EXPLORATIONS = ("gaussian", "epsilon_greedy")
AS_RAN_BASELINES = ("DDPG", "TD3")


# The equal-budget protocol: every row's study has these many trials, none pruned, none queued.
TUNED_TRIALS, TUNED_STARTUP_TRIALS = 8, 5
# What the tuned rows keep fixed beyond the shipped file: ADHDP's actor output stays the thesis's linear one,
# the version whose divergence the delayed updates are meant to cure (the claim needs it to be able to diverge).
TUNED_POLICY_KWARGS = {"ADHDP": {"actor_output": "linear"}, "ADHDP-delayed": {"actor_output": "linear"}}
# DDPG's and TD3's studies search rl-zoo3's space with the minibatch capped at SB3's default, 256 (the space
# goes to 2,048): on one core of this machine a 100,000-step trial took 92 minutes at 1,024 and a trial at 2,048
# does not finish in a sitting (experiments/fair-benchmark.md). The thesis-mode rows draw no minibatch.
TUNED_MAX_BATCH_SIZE = {"DDPG": 256, "TD3": 256}
STUDIES = Path(__file__).parent / "studies" / "tuned"


def grid_points(method: str) -> dict[str, dict[str, float]]:
    """The grid of a method's rows, as {point name: values}, ``p0`` .. ``p7`` in the axes' order."""
    axes = GRIDS[grid_kind(method)]
    combos = itertools.product(*axes.values())
    return {f"p{i}": dict(zip(axes, values, strict=True)) for i, values in enumerate(combos)}


def rows(methods: tuple[str, ...]) -> list[tuple[str, str | None, str | None]]:
    """The protocol's rows, (method, exploration, mode): each thesis variant with both explorations in
    thesis mode, then the baselines."""
    found: list[tuple[str, str | None, str | None]] = []
    for method in methods:
        if method in BASELINES:
            found.append((method, None, None))
        else:
            found += [(method, exploration, "thesis") for exploration in EXPLORATIONS]
    return found


def protocol_file(protocol: str, method: str) -> Path:
    """A method's file of the protocol: ``benchmarks/hyperparams/as-ran/{thesis,baselines}/ALGO.yml``, or for
    ``tuned`` the shipped file (thesis mode's, or the baselines') whose values the study's search space
    replaces."""
    if protocol == "tuned":
        return config_path(method, "thesis")
    if method in BASELINES:
        return HYPERPARAMS / protocol / "baselines" / f"{BASELINES[method]}.yml"
    return HYPERPARAMS / protocol / "thesis" / f"{THESIS_METHODS[method]}.yml"


def label(method: str, exploration: str | None, mode: str | None) -> str:
    return " ".join(part for part in (method, exploration, mode) if part)


def _spec(
    protocol: str,
    row: tuple[str, str | None, str | None],
    task: str,
    seed: int,
    values: dict[str, Any],
    **evaluation: Any,
) -> RunSpec:
    method, exploration, mode = row
    path = protocol_file(protocol, method)
    entries = load_yaml(path)
    if task not in entries:
        raise ConfigError(f"{shown(path)}: no entry for task {task!r}")
    entry = {**entries[task], **values}
    steps = int(entry["n_timesteps"])
    return RunSpec(
        method=method,
        exploration=exploration,
        mode=mode,
        task=task,
        seed=seed,
        steps=steps,
        config_file=shown(path),
        hyperparams=entry,
        **{"eval_every": steps // 10, **evaluation},
    )


def grid_specs(protocol: str, task: str, methods: tuple[str, ...]) -> list[RunSpec]:
    """The grid's runs on one task: every row's every point on every tuning seed, each scored once, at its end,
    on the tuning episodes."""
    specs = []
    for row in rows(methods):
        for name, values in grid_points(row[0]).items():
            for seed in TUNING_SEEDS:
                steps = int(load_yaml(protocol_file(protocol, row[0]))[task]["n_timesteps"])
                specs.append(
                    _spec(
                        protocol, row, task, seed, values, eval_every=steps, eval_episodes=TUNING_EPISODE_COUNT,
                        eval_seed=TUNING_EPISODES, point=name,
                    )
                )  # fmt: skip
    return specs


def grid_score(run: dict[str, Any]) -> float:
    """A grid run's score for the choice: its final score on the tuning episodes; a diverged run scores -inf."""
    return -np.inf if run["failed"] or run["final_score"] is None else float(run["final_score"])


# ---- the equal-budget protocol's studies --------------------------------------------------


def study_name(row: tuple[str, str | None, str | None], task: str) -> str:
    return f"tuned__{label(*row).replace(' ', '__')}__{task}"


def study_journal(row: tuple[str, str | None, str | None], task: str) -> Path:
    """A row's study on ``task``: ``benchmarks/studies/tuned/LABEL__TASK.log`` (kept gzipped, ``.log.gz``)."""
    return STUDIES / f"{label(*row).replace(' ', '__')}__{task}.log"


def study_command(row: tuple[str, str | None, str | None], task: str, logs: Path) -> list[str]:
    """The row's study through rl-zoo3: its search space (the zoo's sampler for DDPG and TD3, its minibatch at
    most ``TUNED_MAX_BATCH_SIZE``; this package's for the thesis's methods, with the row's exploration),
    ``TUNED_TRIALS`` trials with TPE after
    ``TUNED_STARTUP_TRIALS`` random ones, no pruning and no queued trial, each trial the task's full budget
    scored at its end on ``TUNING_EPISODE_COUNT`` episodes of the zoo's evaluation env. The zoo seeds its
    generators once from tuning seed 100 (its trials are not seeded one by one), so the trials' episodes
    come from there, never from the held-out episodes' seeds; a study continued after a stop has its sampler
    seeded from 100 and its trial count (``python -m sb3_contcontrol.zoo``), so it draws no point twice."""
    method, exploration, _ = row
    path = protocol_file("tuned", method)
    steps = int(load_yaml(path)[task]["n_timesteps"])
    command = [
        sys.executable, "-m", "sb3_contcontrol.zoo", "train", "--algo", zoo_algo(method), "--env", task,
        "--conf-file", str(path), "-optimize", "--max-total-trials", str(TUNED_TRIALS), "-n", str(steps),
        "--n-evaluations", "1", "--n-startup-trials", str(TUNED_STARTUP_TRIALS),
        "--eval-episodes", str(TUNING_EPISODE_COUNT), "--seed", str(TUNING_SEEDS[0]), "--num-threads", "1",
        "--sampler", "tpe", "--pruner", "none", "--storage", str(study_journal(row, task)),
        "--study-name", study_name(row, task), "--no-optim-plots", "-f", str(logs), "--verbose", "0",
    ]  # fmt: skip
    if method in TUNED_MAX_BATCH_SIZE:
        command += ["--max-batch-size", str(TUNED_MAX_BATCH_SIZE[method])]
    params = [f"exploration:{exploration!r}"] if exploration is not None else []
    if method in TUNED_POLICY_KWARGS:  # the sampler keeps the keys it does not search
        params.append(f"policy_kwargs:{policy_kwargs_text(TUNED_POLICY_KWARGS[method])!r}")
    return command + (["-params", *params] if params else [])


def _load_study(row: tuple[str, str | None, str | None], task: str) -> Any:
    """The row's study on ``task``, or None when it has not begun."""
    import optuna

    from benchmarks.tune import journal_storage, unpack

    path = study_journal(row, task)
    unpack(path)
    if not path.exists():
        return None
    try:
        return optuna.load_study(study_name=study_name(row, task), storage=journal_storage(path))
    except KeyError:
        return None


def counted_trials(study: Any) -> list[Any]:
    """The trials that count toward the budget: finished, or pruned (in this protocol only a diverged trial
    is: rl-zoo3 prunes a trial that raises ``ValueError``, as :class:`~sb3_contcontrol.DivergenceError` is)."""
    from optuna.trial import TrialState

    return [trial for trial in study.trials if trial.state in (TrialState.COMPLETE, TrialState.PRUNED)]


def best_values(
    algo: str, study: Any, policy_kwargs: dict[str, Any] | None = None
) -> tuple[Any, dict[str, Any]] | None:
    """The study's best finished trial (ties: the first) and its values as a file's entry writes them (the
    algorithm's converter, ``policy_kwargs`` as text, with the keys of ``policy_kwargs`` the trial did not
    sample); None when no trial finished."""
    from optuna.trial import TrialState
    from rl_zoo3.hyperparams_opt import HYPERPARAMS_CONVERTER

    from sb3_contcontrol.zoo import register

    finished = [trial for trial in study.trials if trial.state == TrialState.COMPLETE]
    if not finished:
        return None
    best = max(finished, key=lambda trial: (trial.value, -trial.number))
    register()
    values = dict(HYPERPARAMS_CONVERTER[algo](best.params))
    if "noise_type" in values and values["noise_type"] is None:
        # rl-zoo3's sampler adds no noise then, so the trial kept the file's own: so does the entry.
        values.pop("noise_type")
        values.pop("noise_std", None)
    if isinstance(values.get("policy_kwargs"), dict):
        values["policy_kwargs"] = policy_kwargs_text({**(policy_kwargs or {}), **values["policy_kwargs"]})
    return best, values


def run_studies(task: str, methods: tuple[str, ...], jobs: int | None, logs: Path) -> None:
    """Every row's study on ``task`` brought to ``TUNED_TRIALS`` counted trials, ``jobs`` studies at once (each
    one process, one trial at a time). A study stopped part-way goes on from its journal: the trial it left
    running is marked failed and does not count.

    Stopped by SIGTERM or Ctrl-C, it stops its studies' processes, marks the trials they were running failed
    and packs every journal it touched, so the ``.log.gz`` files are ready to commit as they are
    (:func:`benchmarks.tune.run_processes`)."""
    from benchmarks.tune import Start, fail_stale_trials, pack, run_processes

    def one(row: tuple[str, str | None, str | None], start: Start) -> str:
        path = study_journal(row, task)
        path.parent.mkdir(parents=True, exist_ok=True)
        _load_study(row, task)  # unpacks the journal
        fail_stale_trials(path)
        with path.with_suffix(".out").open("a") as log:
            returncode = start(study_command(row, task, logs), log)
        if returncode is None:
            return f"{study_name(row, task)}: not started (stopping)"
        pack(path)
        study = _load_study(row, task)
        counted = len(counted_trials(study)) if study is not None else 0
        return f"{study_name(row, task)}: exit {returncode}, {counted}/{TUNED_TRIALS} trials"

    def stopped(row: tuple[str, str | None, str | None]) -> None:
        path = study_journal(row, task)
        stale = fail_stale_trials(path)
        pack(path)
        if stale:
            print(f"{study_name(row, task)}: stopped, {stale} running trial(s) marked failed", flush=True)

    todo = []
    for row in rows(methods):
        study = _load_study(row, task)
        if study is None or len(counted_trials(study)) < TUNED_TRIALS:
            todo.append(row)
    print(f"{task}: {len(todo)} studies to run", flush=True)
    run_processes(todo, one, jobs or os.cpu_count() or 1, stopped)


def choose_tuned(task: str, methods: tuple[str, ...], results: Path) -> dict[str, Any]:
    """Each row's best trial, for the rows whose study has its ``TUNED_TRIALS`` counted trials on ``task``;
    merged into ``RESULTS/chosen.json``."""
    path = results / "chosen.json"
    chosen = json.loads(path.read_text()) if path.exists() else {}
    for row in rows(methods):
        study = _load_study(row, task)
        if study is None or len(counted_trials(study)) < TUNED_TRIALS:
            continue
        found = best_values(zoo_algo(row[0]), study, TUNED_POLICY_KWARGS.get(row[0]))
        if found is None:
            print(f"{study_name(row, task)}: no trial finished (every one diverged): not evaluated", flush=True)
            continue
        best, values = found
        chosen.setdefault(task, {})[label(*row)] = {
            "trial": best.number,
            "tuning_score": best.value,
            "values": values,
            "trials": len(counted_trials(study)),
            "study": str(study_journal(row, task).relative_to(STUDIES.parent.parent)) + ".gz",
        }
    results.mkdir(parents=True, exist_ok=True)
    write_json(path, chosen)
    return chosen


def choose(protocol: str, task: str, methods: tuple[str, ...], results: Path) -> dict[str, Any]:
    """Each row's point with the best mean grid score over the tuning seeds (ties: the first point), for
    the rows whose grid is complete on ``task``; merged into ``RESULTS/chosen.json``."""
    recorded = {run["run_id"]: run for run in load_runs(results / "grid")}
    path = results / "chosen.json"
    chosen = json.loads(path.read_text()) if path.exists() else {}
    for row in rows(methods):
        specs = [spec for spec in grid_specs(protocol, task, (row[0],)) if spec.exploration == row[1]]
        runs = [recorded.get(spec.run_id) for spec in specs]
        if any(run is None or run["fingerprint"] != spec.fingerprint() for run, spec in zip(runs, specs, strict=True)):
            continue
        means = {
            name: float(np.mean([grid_score(run) for run in runs if run["point"] == name]))
            for name in grid_points(row[0])
        }
        best = max(means, key=lambda name: (means[name], -int(name[1:])))
        chosen.setdefault(task, {})[label(*row)] = {
            "point": best,
            "values": grid_points(row[0])[best],
            "tuning_seeds": list(TUNING_SEEDS),
            "means": {name: (None if np.isinf(mean) else mean) for name, mean in means.items()},
        }
    write_json(path, chosen)
    return chosen


def evaluation_specs(protocol: str, task: str, methods: tuple[str, ...], results: Path) -> list[RunSpec]:
    """The chosen rows' runs on the evaluation seeds, scored on held-out episodes; rows not chosen yet are
    left out."""
    path = results / "chosen.json"
    chosen = (json.loads(path.read_text()) if path.exists() else {}).get(task, {})
    specs = []
    for row in rows(methods):
        if label(*row) not in chosen:
            continue
        values = chosen[label(*row)]["values"]
        for seed in EVALUATION_SEEDS:
            specs.append(
                _spec(
                    protocol, row, task, seed, values, eval_episodes=CURVE_EPISODES, eval_seed=HELD_OUT_EPISODES,
                    final_episodes=FINAL_EPISODES,
                )
            )  # fmt: skip
    return specs


def measure_compute(
    protocol: str, tasks: tuple[str, ...], methods: tuple[str, ...], results: Path, again: bool = False
) -> Path:
    """The protocol's compute axis: each chosen row's CPU-seconds per step on each task, all of a task's rows
    measured in one sitting against DDPG's (``benchmarks.compute.measure``), into ``RESULTS/compute.json``.

    A task is measured only when every row of ``methods`` is chosen on it, DDPG among them: an axis with
    rows missing would be measured again, in another sitting, when they came.
    """
    from benchmarks import compute

    if compute.REFERENCE not in methods:
        raise ConfigError(f"methods={list(methods)}: the compute axis needs its reference, {compute.REFERENCE}")
    by_task = {}
    for task in tasks:
        specs = evaluation_specs(protocol, task, methods, results)
        missing = sorted({label(*row) for row in rows(methods)} - {spec.label for spec in specs})
        if missing:
            raise ConfigError(
                f"task {task!r}: rows not chosen yet, {missing}; run the {protocol} protocol's choice "
                "(--stage choose) before its compute axis"
            )
        by_task[task] = compute.configurations(specs)[task]
    return compute.measure(by_task, results, again=again, log=lambda line: print(line, flush=True))


def _episodes(run: dict[str, Any]) -> int:
    """The evaluation episodes a run was scored on in all: its curve's points but the last, each of
    ``eval_episodes`` (10 where not recorded, the suites' number), and the last, its final scores."""
    return run.get("eval_episodes", 10) * (len(run["curve"]) - 1) + len(run["final_scores"])


def _probe(runs: list[dict[str, Any]]) -> str:
    probes = [run["probe_cpu_seconds"][0] for run in runs if run.get("probe_cpu_seconds")]
    return f"{np.median(probes):.3f}" if probes else "–"


def _seconds(runs: list[dict[str, Any]], episodes: int) -> float | None:
    """The mean wall seconds of a run like these with ``episodes`` evaluation episodes in all: its training
    seconds and, per episode, what these runs' evaluations took (``seconds - train_seconds`` over their
    episodes). The mean, not the median: what is estimated is a sum of runs, and a study's trials are
    heavy-tailed (one DDPG trial with a large minibatch costs as much as ten others)."""
    timed = [run for run in runs if run.get("train_seconds") and run.get("seconds")]
    if not timed:
        return None
    per_episode = [(run["seconds"] - run["train_seconds"]) / _episodes(run) for run in timed if run["curve"]]
    return float(np.mean([run["train_seconds"] for run in timed]) + episodes * np.mean(per_episode or [0.0]))


def _median_probe(runs: list[dict[str, Any]]) -> float | None:
    probes = [run["probe_cpu_seconds"][0] for run in runs if run.get("probe_cpu_seconds")]
    return float(np.median(probes)) if probes else None


def _seconds_to_go(
    lab: str,
    count: int,
    done: list[dict],
    protocol_runs: list[dict],
    suite: list[dict],
    episodes: int,
    suite_scale: float = 1.0,
    elsewhere: list[dict] | None = None,
) -> float:
    """The estimated seconds of row ``lab``'s runs not yet recorded in one task and stage (``count`` planned,
    ``done`` the stage's recorded runs of the task), from the first of these with a finished run: the row's
    runs of the stage; its runs of the other stage (``protocol_runs``, the task's; only the one marked
    ``chosen`` when there is one, the trial whose settings the evaluation trains); its runs of the stage on
    the other tasks (``elsewhere``: a study's trials, which train each thesis task's same 100,000 steps); the
    ``suite``'s of the row, times ``suite_scale`` (how much slower the protocol's machine is than the
    suite's); the stage's of any row; the task's."""
    mine = [run for run in done if run["label"] == lab]
    left = count - len(mine)
    if left <= 0:
        return 0.0
    theirs = [run for run in protocol_runs if run["label"] == lab]
    candidates = (
        mine,
        [run for run in theirs if run.get("chosen")] or theirs,
        [run for run in elsewhere or [] if run["label"] == lab],
        [run for run in suite if run["label"] == lab],
        done,
        protocol_runs,
    )
    index, like = next(
        ((index, runs) for index, runs in enumerate(candidates) if any(not run["failed"] for run in runs)), (0, [])
    )
    scale = suite_scale if index == 3 else 1.0
    return left * scale * (_seconds([run for run in like if not run["failed"]], episodes) or 0.0)


def _trial_records(tasks: tuple[str, ...], methods: tuple[str, ...]) -> list[dict[str, Any]]:
    """The tuned protocol's counted trials as the cost table reads runs: task, label, wall seconds, and
    ``chosen`` on the trial the choice takes (so far), the best finished one (ties: the first)."""
    records = []
    for task in tasks:
        for row in rows(methods):
            study = _load_study(row, task)
            trials = counted_trials(study) if study is not None else []
            finished = [trial for trial in trials if trial.state.name == "COMPLETE"]
            best = max(finished, key=lambda trial: (trial.value, -trial.number)) if finished else None
            for trial in trials:
                seconds = trial.duration.total_seconds() if trial.duration is not None else None
                failed = None if trial.state.name == "COMPLETE" else "pruned (diverged)"
                records.append(
                    {"task": task, "label": label(*row), "seconds": seconds, "train_seconds": seconds,
                     "failed": failed, "curve": [], "chosen": trial is best}
                )  # fmt: skip
    return records


def cost_table(
    protocol: str, tasks: tuple[str, ...], methods: tuple[str, ...], results: Path, reference: Path
) -> list[str]:
    """The protocol's cost: per task and stage, the runs (a study's: trials) planned and recorded, the
    core-hours the recorded ones took (their wall seconds, one a core) and an estimate of the rest. A run not
    yet recorded is estimated, with the evaluation episodes its stage scores, from the mean of the first of
    these that has a finished run: the recorded runs of its row, task and stage; of its row and task in the
    other stage; a study's: its row's trials on the other tasks; the ``reference`` folder's runs of its row
    and task (a suite's); the task's recorded runs of the stage; the task's recorded runs."""
    if protocol == "tuned":
        first, per_row = "study", TUNED_TRIALS
        recorded = {first: _trial_records(tasks, methods), "evaluation": load_runs(results)}
    else:
        first, per_row = "grid", GRID_SIZE * len(TUNING_SEEDS)
        recorded = {first: load_runs(results / "grid"), "evaluation": load_runs(results)}
    suite = load_runs(reference) if runs_file(reference).exists() else []
    here, there = _median_probe([run for runs in recorded.values() for run in runs]), _median_probe(suite)
    suite_scale = here / there if here and there else 1.0
    points = CURVE_EPISODES * 9 + FINAL_EPISODES  # nine curve points, then the final one
    lines = [
        "| task | stage | runs planned | recorded | core-hours spent | speed probe (s) | core-hours to go (estimate) |",
        "|---|---|---|---|---|---|---|",
    ]
    totals = [0.0, 0.0]
    for task in tasks:
        labels = [label(*row) for row in rows(methods)]
        for stage, planned, episodes in (
            (first, {lab: per_row for lab in labels}, TUNING_EPISODE_COUNT),
            ("evaluation", {lab: len(EVALUATION_SEEDS) for lab in labels}, points),
        ):
            done = [run for run in recorded[stage] if run["task"] == task and run["label"] in planned]
            spent = sum(run["seconds"] for run in done if run.get("seconds"))
            protocol_runs = [run for runs in recorded.values() for run in runs if run["task"] == task]
            task_suite = [run for run in suite if run["task"] == task]
            elsewhere = [run for run in recorded[stage] if run["task"] != task] if stage == "study" else None
            to_go = sum(
                _seconds_to_go(lab, count, done, protocol_runs, task_suite, episodes, suite_scale, elsewhere)
                for lab, count in planned.items()
            )
            totals[0] += spent
            totals[1] += to_go
            hours = f"{spent / 3600:.1f} | {_probe(done)} | {to_go / 3600:.1f}"
            lines.append(f"| {task} | {stage} | {sum(planned.values())} | {len(done)} | {hours} |")
    lines.append(f"| all | | | | {totals[0] / 3600:.1f} | | {totals[1] / 3600:.1f} |")
    lines += [
        "",
        "Speed probe: the median of the runs' `speed_probe` before training (seconds; larger is slower). A row "
        "with no run of its own on the task is estimated from the reference folder's runs of it, whose probe "
        f"was {_probe(suite)}"
        + (
            f", times the ratio of the protocol's runs' probe to theirs ({here:.3f} / {there:.3f} = {suite_scale:.2f})."
            if here and there
            else "."
        ),
    ]
    return lines


def run(
    protocol: str,
    stage: str,
    tasks: tuple[str, ...],
    methods: tuple[str, ...],
    results: Path,
    jobs: int | None,
    max_slowdown: float | None = 1.5,
    again: bool = False,
) -> None:
    """Do ``stage`` of ``protocol`` for ``tasks``, one task after another: ``grid`` (as-ran) or ``study``
    (tuned), ``choose``, ``evaluate``, or ``all`` three; ``cost`` prints the cost table instead, and
    ``compute`` measures the chosen rows' compute axis (:func:`measure_compute`; not part of ``all``: run it
    alone, with nothing else on the machine).

    :param max_slowdown: the evaluation's check of the machine's speed against its saved runs
        (``benchmarks.harness.check_machine_speed``; 0: none). The grid has none: a grid run is used
        only for its score, never for its CPU-seconds.
    :param again: ``compute``: measure the tasks already in ``RESULTS/compute.json`` again
    """
    from benchmarks.harness import run_grid, write_references
    from benchmarks.report import write_report

    if stage == "cost":
        print("\n".join(cost_table(protocol, tasks, methods, results, RESULTS / "thesis")))
        return
    if stage == "compute":
        print(measure_compute(protocol, tasks, methods, results, again))
        return
    for task in tasks:
        if stage in ("grid", "all") and protocol == "as-ran":
            run_grid(grid_specs(protocol, task, methods), results / "grid", jobs, max_slowdown=0)
        if stage in ("study", "all") and protocol == "tuned":
            run_studies(task, methods, jobs, Path("results") / "tune-logs")
        if stage in ("choose", "all"):
            if protocol == "tuned":
                choose_tuned(task, methods, results)
            else:
                choose(protocol, task, methods, results)
        if stage in ("evaluate", "all"):
            write_references(results, [task], episodes=FINAL_EPISODES, seed=HELD_OUT_EPISODES, bounds=True)
            specs = evaluation_specs(protocol, task, methods, results)
            if specs:
                run_grid(specs, results, jobs, max_slowdown=max_slowdown)
    if stage in ("evaluate", "all") and load_runs(results):
        print(f"report: {write_report(results)}")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("protocol", choices=PROTOCOLS)
    parser.add_argument(
        "--stage",
        default="all",
        choices=["grid", "study", "choose", "evaluate", "all", "cost", "compute"],
        help="grid: as-ran's; study: tuned's; cost: print the runs planned and recorded, the core-hours spent "
        "and an estimate of the rest; compute: measure the chosen rows' CPU-seconds per step, all of a task's in "
        "one sitting (run it alone, after the choice)",
    )
    parser.add_argument("--tasks", nargs="+", default=None, help="a subset of the thesis's tasks, in this order")
    parser.add_argument("--methods", nargs="+", default=None, help="a subset of the rows' methods")
    parser.add_argument(
        "--results", type=Path, default=None, help="results folder (default: benchmarks/results/PROTOCOL)"
    )
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="runs at once")
    parser.add_argument(
        "--max-slowdown",
        type=float,
        default=1.5,
        help="the evaluation stops when the machine is this many times slower than when its saved runs were "
        "made (0: no check; the grid is never checked)",
    )
    parser.add_argument("--again", action="store_true", help="compute: measure the tasks already measured again")
    args = parser.parse_args(argv)
    first = {"as-ran": "grid", "tuned": "study"}[args.protocol]
    if args.stage in ("grid", "study") and args.stage != first:
        parser.error(f"--stage {args.stage}: the {args.protocol} protocol's first stage is {first}")
    try:
        tasks = select(args.tasks, THESIS_TASKS, "task")
        methods = select(args.methods, (*THESIS_METHODS, *AS_RAN_BASELINES), "method")
        results = args.results or RESULTS / args.protocol
        run(args.protocol, args.stage, tasks, methods, results, args.jobs, args.max_slowdown, args.again)
    except ConfigError as error:
        parser.exit(2, f"error: {error}\n")


if __name__ == "__main__":
    main()
