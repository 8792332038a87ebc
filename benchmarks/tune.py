"""The tuning studies: one Optuna study per variant and thesis task, through rl-zoo3.

    python -m benchmarks.tune --algos cai ia --tasks ThesisTracking-v0 --trials 24 --steps 100000 --jobs 2

Each study is ``python -m sb3_contcontrol.zoo train --algo ALGO --env TASK -optimize`` with the
flags below, on the tuning seed 100 (the evaluation seeds are 0-9), its journal kept in
``benchmarks/studies/MODE/ALGO__TASK.log`` (the zoo stores the command in the study's user
attributes). ``--max-total-trials`` counts the trials already in the journal, so the same
command started again continues a study where it stopped, in this session or a later one; a
trial that a killed study left running is marked failed first (and does not count). The shipped
file's settings are queued as the study's next trial once (``warm_start``), so the best trial is
at least as good on the tuning seed as what it would replace.
``--summary`` prints the best trial of every study found; ``--apply`` writes the best trial of each
study named by ``--algos``/``--tasks`` into its shipped file, marked with the study (``apply_best``).
"""

import argparse
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

STUDIES = Path(__file__).parent / "studies"
THESIS_ALGOS = ("wf", "adhdp", "adhdp-delayed", "ia", "ia-delayed", "cai", "cai-var")
THESIS_TASKS = ("ThesisTracking-v0", "ThesisTrackingObstacle-v0", "ThesisCartPole-v0")
TUNING_SEED = 100


def journal(mode: str, algo: str, task: str) -> Path:
    return STUDIES / mode / f"{algo}__{task}.log"


def command(algo: str, task: str, mode: str, trials: int, steps: int, logs: Path) -> list[str]:
    return [
        sys.executable, "-m", "sb3_contcontrol.zoo", "train", "--algo", algo, "--env", task, "--mode", mode,
        "-optimize", "--max-total-trials", str(trials), "-n", str(steps), "--n-evaluations", "5",
        "--n-startup-trials", "5", "--eval-episodes", "5", "--seed", str(TUNING_SEED), "--num-threads", "1",
        "--storage", str(journal(mode, algo, task)), "--study-name", f"{mode}__{algo}__{task}",
        "--no-optim-plots", "-f", str(logs), "--verbose", "0",
    ]  # fmt: skip


def fail_stale_trials(path: Path) -> int:
    """Mark the trials a killed study left RUNNING as FAIL (one process runs a study, so at its start
    any RUNNING trial is stale), so that ``--max-total-trials`` counts only real trials."""
    import optuna
    from optuna.trial import TrialState

    if not path.exists():
        return 0
    storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(path)))
    stale = 0
    for summary in optuna.get_all_study_summaries(storage):
        study = optuna.load_study(study_name=summary.study_name, storage=storage)
        for trial in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
            storage.set_trial_state_values(trial._trial_id, TrialState.FAIL)
            stale += 1
    return stale


def warm_start(path: Path, mode: str, algo: str, task: str, trials: int | None = None) -> bool:
    """Queue the shipped file's settings as the study's next trial, once per study (user attribute
    ``shipped``), so that a study is never worse on the tuning seed than the values it would replace.
    Returns False when the study already has it or its ``trials``, or the search space cannot express
    the file."""
    import optuna

    from sb3_contcontrol.zoo.config import config_file, load_entry
    from sb3_contcontrol.zoo.hyperparams_opt import shipped_params

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(path)))
    study = optuna.create_study(
        storage=storage, study_name=f"{mode}__{algo}__{task}", direction="maximize", load_if_exists=True
    )
    done = study.get_trials(deepcopy=False)
    if any("shipped" in trial.user_attrs for trial in done) or (trials is not None and len(done) >= trials):
        return False
    file = config_file(algo, mode)
    try:
        params = shipped_params(load_entry(file, task), algo, online=mode == "thesis")
    except ValueError as error:
        print(f"{mode} {algo} {task}: no warm start ({error})", flush=True)
        return False
    study.enqueue_trial(params, user_attrs={"shipped": f"{file.parent.name}/{file.name}"})
    return True


def run_study(algo: str, task: str, mode: str, trials: int, steps: int, logs: Path) -> str:
    path = journal(mode, algo, task)
    path.parent.mkdir(parents=True, exist_ok=True)
    fail_stale_trials(path)
    warm_start(path, mode, algo, task, trials)
    start = time.perf_counter()
    log = path.with_suffix(".out")
    with log.open("a") as stream:
        result = subprocess.run(command(algo, task, mode, trials, steps, logs), stdout=stream, stderr=stream)
    return f"{mode} {algo} {task}: exit {result.returncode}, {time.perf_counter() - start:.0f} s"


def summary(folder: Path = STUDIES) -> str:
    """A table of every study in ``folder``: its trials and its best trial."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    lines = [
        "| study | trials (complete, pruned, failed) | best value | best trial | its parameters |",
        "|---" * 5 + "|",
    ]
    for path in sorted(folder.glob("*/*.log")):
        storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(path)))
        for study in optuna.get_all_study_summaries(storage):
            loaded = optuna.load_study(study_name=study.study_name, storage=storage)
            states = [t.state.name for t in loaded.trials]
            counts = (
                f"{len(states)} ({states.count('COMPLETE')}, {states.count('PRUNED')}, {states.count('FAIL')} failed)"
            )
            try:
                best = loaded.best_trial
                params = ", ".join(
                    f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}" for k, v in best.params.items()
                )
                lines.append(f"| {study.study_name} | {counts} | {best.value:.1f} | {best.number} | {params} |")
            except ValueError:
                lines.append(f"| {study.study_name} | {counts} | - | - | - |")
    return "\n".join(lines)


def _yaml_value(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, str) and value.startswith("lin_"):
        return f"lin_{float(value[4:]):.4g}"
    return str(value)


def _policy_kwargs_text(policy_kwargs: dict[str, Any]) -> str:
    def literal(value: Any) -> str:
        if isinstance(value, type):
            return f"nn.{value.__name__}"
        if isinstance(value, float):
            return f"{value:.4g}"
        return repr(value)

    return '"dict(' + ", ".join(f"{key}={literal(value)}" for key, value in policy_kwargs.items()) + ')"'


def apply_best(mode: str, algo: str, task: str, trials: int, file: Path | None = None) -> str:
    """Write a finished study's best trial into the shipped file's entry for ``task`` (values to 4
    significant digits), marked with the study; when the best trial is the queued shipped settings,
    only the mark changes (the study kept them). The entry's other keys and comments stay."""
    import optuna

    from sb3_contcontrol.zoo.config import config_file
    from sb3_contcontrol.zoo.hyperparams_opt import convert_params

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    path = journal(mode, algo, task)
    storage = optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(path)))
    study = optuna.load_study(study_name=f"{mode}__{algo}__{task}", storage=storage)
    best = study.best_trial
    file = file or config_file(algo, mode)
    lines = file.read_text().splitlines()
    start = lines.index(f"{task}:")
    end = next((i for i in range(start + 1, len(lines)) if not lines[i].strip()), len(lines))
    marks = ("  # Tuned", "  # Study", "  # best of", "  # (trial", "  # Command")
    body = [line for line in lines[start + 1 : end] if not line.startswith(marks)]
    shown = f"benchmarks/studies/{mode}/{algo}__{task}.log"
    command = f"python -m benchmarks.tune --mode {mode} --algos {algo} --tasks {task} --trials {trials}"
    if "shipped" in best.user_attrs:
        mark = [
            f"  # Study {study.study_name} ({shown}): its best trial of {len(study.trials)}",
            f"  # (trial {best.number}, tuning seed 100) is these settings, queued first; kept as they are.",
            f"  # Command: {command}",
        ]
    else:
        mark = [
            f"  # Tuned: study {study.study_name} ({shown}),",
            f"  # best of {len(study.trials)} trials (trial {best.number}), tuning seed 100, values to 4 digits.",
            f"  # Command: {command}",
        ]
        values = convert_params(best.params)
        policy_kwargs = values.pop("policy_kwargs")
        index = {line.split(":")[0].strip(): i for i, line in enumerate(body) if line.startswith("  ") and not
                 line.startswith("    ") and ":" in line}  # fmt: skip
        new_lines = {key: f"  {key}: {_yaml_value(value)}" for key, value in values.items()}
        new_lines["policy_kwargs"] = f"  policy_kwargs: {_policy_kwargs_text(policy_kwargs)}"
        for key, line in new_lines.items():
            if key in index:
                body[index[key]] = line
            else:  # before policy_kwargs (or env_kwargs, or at the end)
                anchor = index.get("policy_kwargs", index.get("env_kwargs", len(body)))
                body.insert(anchor, line)
                index = {k: (i + 1 if i >= anchor else i) for k, i in index.items()}
    lines[start + 1 : end] = mark + body
    text = "\n".join(lines) + "\n"
    tmp = file.with_suffix(".tmp")
    tmp.write_text(text)
    tmp.replace(file)  # atomic: the file is never half-written
    kept = " (the shipped settings)" if "shipped" in best.user_attrs else ""
    return f"{file}: {task} <- trial {best.number} ({best.value:.1f}){kept}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algos", nargs="+", default=list(THESIS_ALGOS), choices=THESIS_ALGOS)
    parser.add_argument("--tasks", nargs="+", default=list(THESIS_TASKS), choices=THESIS_TASKS)
    parser.add_argument("--mode", default="thesis", choices=["thesis", "replay"])
    parser.add_argument("--trials", type=int, default=24, help="trials in all, per study")
    parser.add_argument("--steps", type=int, default=100_000, help="steps per trial")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="studies at once")
    parser.add_argument("--logs", type=Path, default=Path("results/tune-logs"), help="the zoo's log folder")
    parser.add_argument("--summary", action="store_true", help="only print the best trial of each study")
    parser.add_argument("--apply", action="store_true", help="write each finished study's best trial into its file")
    args = parser.parse_args()
    if args.apply:
        for task in args.tasks:
            for algo in args.algos:
                if journal(args.mode, algo, task).exists():
                    print(apply_best(args.mode, algo, task, args.trials))
        return
    if not args.summary:
        studies = [(algo, task) for task in args.tasks for algo in args.algos]
        with ThreadPoolExecutor(max_workers=args.jobs) as pool:
            runs = [
                pool.submit(run_study, algo, task, args.mode, args.trials, args.steps, args.logs)
                for algo, task in studies
            ]
            for run in runs:
                print(run.result(), flush=True)
    print(summary())


if __name__ == "__main__":
    main()
