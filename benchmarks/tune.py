"""The tuning studies: one Optuna study per variant and thesis task, through rl-zoo3.

    python -m benchmarks.tune --algos cai ia --tasks ThesisTracking-v0 --trials 24 --steps 100000 --jobs 2

Each study is ``python -m sb3_contcontrol.zoo train --algo ALGO --env TASK -optimize`` with the
flags below, on the tuning seed 100 (the evaluation seeds are 0-9), its journal kept in
``benchmarks/studies/MODE/ALGO__TASK.log`` (the zoo stores the command in the study's user
attributes). ``--max-total-trials`` counts the trials already in the journal, so the same
command started again continues a study where it stopped, now or in a later sitting; a
trial that a killed study left running is marked failed first (and does not count). The shipped
file's settings are queued as the study's next trial once (``warm_start``), so the best trial is
at least as good on the tuning seed as what it would replace.
``--summary`` prints the best trial of every study found; ``--validate K`` trains each study's K best
trials again on other tuning seeds (``--validation-seeds``, 101-103) and records the best mean;
``--folder NAME`` keeps the studies' journals in ``benchmarks/studies/NAME/`` instead of the mode's
folder (a study apart from an earlier one on the same task, e.g. over a wider space); give it to
``--validate`` and ``--apply`` too. ``--pruner none`` runs every trial to its end (the zoo's median
pruner, the default, judges a trial by its early evaluations, which a decaying exploration makes
look worse than they end). ``--enqueue NAME=JSON ...`` queues the file's settings with those raw
values in their place as the next trial of each study (then runs the studies as without it), for a
point a probe found;
``--apply`` writes each study's chosen trial (validated, or else its best) into its shipped file,
marked with the study (``apply_best``); given with ``--validate``, it applies what that validation chose.

The repository keeps each journal gzipped, ``ALGO__TASK.log.gz`` (a tenth of the size); every command
here unpacks it to the plain journal Optuna works on, and packs the journals it touched when it ends.
Stopped by Ctrl-C or SIGTERM, it stops its studies' processes and marks the trials they were running
failed before it packs, so the ``.log.gz`` files can be committed as they are.
"""

import argparse
import contextlib
import gzip
import json
import math
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import IO, Any, TypeVar

import numpy as np

from benchmarks.atomic import write_bytes
from benchmarks.configs import STANDARD_TASKS, THESIS_TASKS
from sb3_contcontrol.zoo.config import THESIS_ALGOS

STUDIES = Path(__file__).parent / "studies"
TUNING_SEED = 100
SHIPPED = "shipped"  # validation's name for the file's entry run as it is
T = TypeVar("T")


def journal(mode: str, algo: str, task: str, folder: str | None = None) -> Path:
    """A study's journal: ``benchmarks/studies/FOLDER/ALGO__TASK.log``, the folder by default the mode's,
    unpacked from its gzipped copy when that is newer (:func:`unpack`)."""
    path = STUDIES / (folder or mode) / f"{algo}__{task}.log"
    unpack(path)
    return path


def packed(path: Path) -> Path:
    """Where the repository keeps the journal at ``path``: gzipped, beside it."""
    return path.with_name(path.name + ".gz")


def unpack(path: Path) -> None:
    """Make the plain journal from its gzipped copy when the plain one is missing or older."""
    copy = packed(path)
    if copy.exists() and (not path.exists() or path.stat().st_mtime < copy.stat().st_mtime):
        write_bytes(path, gzip.decompress(copy.read_bytes()))


def pack(path: Path) -> None:
    """Write the journal's gzipped copy (the same bytes for the same journal: no time stamp inside)."""
    if path.exists():
        data = gzip.compress(path.read_bytes(), compresslevel=9, mtime=0)
        if not packed(path).exists() or packed(path).read_bytes() != data:
            write_bytes(packed(path), data)


def command(
    algo: str, task: str, mode: str, trials: int, steps: int, logs: Path, folder: str | None = None,
    pruner: str = "median",
) -> list[str]:  # fmt: skip
    return [
        sys.executable, "-m", "sb3_contcontrol.zoo", "train", "--algo", algo, "--env", task, "--mode", mode,
        "-optimize", "--max-total-trials", str(trials), "-n", str(steps), "--n-evaluations", "5",
        "--n-startup-trials", "5", "--eval-episodes", "5", "--seed", str(TUNING_SEED), "--num-threads", "1",
        "--storage", str(journal(mode, algo, task, folder)), "--study-name", f"{mode}__{algo}__{task}",
        "--pruner", pruner, "--no-optim-plots", "-f", str(logs), "--verbose", "0",
    ]  # fmt: skip


def journal_storage(path: Path) -> Any:
    """Optuna's storage on the journal file at ``path`` (the one way the benchmarks open a journal)."""
    import optuna

    return optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(str(path)))


def open_study(path: Path, mode: str, algo: str, task: str) -> Any:
    """The study ``MODE__ALGO__TASK`` in the journal at ``path``, created when it is not there yet."""
    import optuna

    storage = journal_storage(path)
    return optuna.create_study(
        storage=storage, study_name=f"{mode}__{algo}__{task}", direction="maximize", load_if_exists=True
    )


def fail_stale_trials(path: Path) -> int:
    """Mark the trials a killed study left RUNNING as FAIL (one process runs a study, so at its start
    any RUNNING trial is stale), so that ``--max-total-trials`` counts only real trials."""
    import optuna
    from optuna.trial import TrialState

    if not path.exists():
        return 0
    storage = journal_storage(path)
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
    study = open_study(path, mode, algo, task)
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


def enqueue(path: Path, mode: str, algo: str, task: str, values: dict[str, Any]) -> dict[str, Any]:
    """Queue the shipped file's settings with ``values`` in their place as the study's next trial (user
    attribute ``enqueued``), e.g. what a probe found outside the trials so far. ``values`` are raw values
    as the sampler names them (``trial.params``: ``net_arch="64x64"``, ``exploration_schedule="linear"``).

    :return: the queued trial's raw values
    """
    import optuna

    from sb3_contcontrol.zoo.config import config_file, load_entry
    from sb3_contcontrol.zoo.hyperparams_opt import shipped_params

    params = shipped_params(load_entry(config_file(algo, mode), task), algo, online=mode == "thesis")
    unknown = sorted(set(values) - set(params))
    if unknown:
        raise ValueError(f"--enqueue {unknown}: not in the search space; its names are {sorted(params)}")
    params.update(values)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = open_study(path, mode, algo, task)
    study.enqueue_trial(params, user_attrs={"enqueued": values})
    return params


def prepare(mode: str, algo: str, task: str, trials: int, folder: str | None = None) -> Path:
    """A study's journal made ready for more trials: its folder made, the trials a killed study left
    running marked failed, and the file's settings queued once (:func:`warm_start`)."""
    path = journal(mode, algo, task, folder)
    path.parent.mkdir(parents=True, exist_ok=True)
    fail_stale_trials(path)
    warm_start(path, mode, algo, task, trials)
    return path


Start = Callable[[list[str], IO[str]], "int | None"]


def run_study(
    algo: str, task: str, mode: str, trials: int, steps: int, logs: Path, folder: str | None = None,
    pruner: str = "median", *, start: Start,
) -> str:  # fmt: skip
    """One study brought to ``trials`` trials in one zoo process, which ``start`` runs (:func:`run_processes`
    gives one that a stop can reach)."""
    path = prepare(mode, algo, task, trials, folder)
    study = open_study(path, mode, algo, task)
    study.set_user_attr("pruner", pruner)  # for apply_best's mark, which gives the command again
    began = time.perf_counter()
    with path.with_suffix(".out").open("a") as log:
        zoo = command(algo, task, mode, trials, steps, logs, folder, pruner)
        returncode = start(zoo, log)
    if returncode is None:
        return f"{mode} {algo} {task}: not started (stopping)"
    return f"{mode} {algo} {task}: exit {returncode}, {time.perf_counter() - began:.0f} s"


def run_processes(items: list[T], one: Callable[[T, Start], str], jobs: int, stopped: Callable[[T], None]) -> None:
    """``one(item, start)`` for every item, ``jobs`` at once in threads, printing what each returns; ``start(command,
    log)`` runs a study's process, its output to ``log``, and returns its exit code (None when a stop came first).

    Stopped by SIGTERM or Ctrl-C, it terminates the processes, waits for the threads, calls ``stopped(item)`` for
    every item (mark the trials a process was running failed, pack the journal) and raises the stop again, so a
    study's journal is ready to commit as it is and goes on from there when the command is run again."""
    lock = threading.Lock()
    children: list[subprocess.Popen] = []
    stopping = False  # read and set under the lock

    def start(command: list[str], log: IO[str]) -> int | None:
        with lock:
            if stopping:
                return None
            child = subprocess.Popen(command, stdout=log, stderr=log)
            children.append(child)
        return child.wait()

    with stop_on_sigterm(), ThreadPoolExecutor(max_workers=jobs) as pool:
        try:
            for line in pool.map(lambda item: one(item, start), items):
                print(line, flush=True)
        except BaseException:  # SIGTERM (as SystemExit) or Ctrl-C
            with lock:
                stopping = True
                for child in children:
                    child.terminate()
            pool.shutdown(wait=True, cancel_futures=True)
            for item in items:
                stopped(item)
            raise


@contextlib.contextmanager
def stop_on_sigterm() -> Iterator[None]:
    """SIGTERM raises ``SystemExit`` in the main thread while inside (so that cleanup code runs), as Ctrl-C
    raises ``KeyboardInterrupt``; outside the main thread it does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, lambda number, frame: sys.exit(128 + number))
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


def summary(folder: Path = STUDIES) -> str:
    """A table of every study in ``folder``: its trials and its best trial."""
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    lines = [
        "| study | trials (complete, pruned, failed) | best value | best trial | its parameters |",
        "|---" * 5 + "|",
    ]
    for copy in sorted(folder.glob("*/*.log.gz")):
        unpack(copy.with_suffix(""))
    for path in sorted(folder.glob("*/*.log")):
        storage = journal_storage(path)
        for study in optuna.get_all_study_summaries(storage):
            loaded = optuna.load_study(study_name=study.study_name, storage=storage)
            name = study.study_name
            if not name.startswith(f"{path.parent.name}__"):  # a journal kept aside, e.g. replay-thesis-ranges/
                name += f" ({path.parent.name}/)"
            states = [t.state.name for t in loaded.trials]
            counts = (
                f"{len(states)} ({states.count('COMPLETE')}, {states.count('PRUNED')}, {states.count('FAIL')} failed)"
            )
            try:
                best = loaded.best_trial
                params = ", ".join(
                    f"{k}={v:.3g}" if isinstance(v, float) else f"{k}={v}" for k, v in best.params.items()
                )
                lines.append(f"| {name} | {counts} | {best.value:.1f} | {best.number} | {params} |")
            except ValueError:
                lines.append(f"| {name} | {counts} | - | - | - |")
    return "\n".join(lines)


def _yaml_value(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        text = f"{value:.4g}"
        if "e" in text and "." not in text:  # YAML 1.1 reads 1e-05 as a string, 1.0e-05 as a float
            text = text.replace("e", ".0e")
        return text
    if isinstance(value, str) and value.startswith("lin_"):
        return f"lin_{float(value[4:]):.4g}"
    return str(value)


def apply_best(mode: str, algo: str, task: str, file: Path | None = None, folder: str | None = None) -> str:
    """Write a finished study's chosen trial (validated, or else its best) into the shipped file's entry
    for ``task`` (values to 4 significant digits), marked in one comment line with the trial, the study,
    its journal, the validation seeds and the research record's entry; when the chosen trial is the
    queued shipped settings, or the file's own entry validated best, only the mark changes. The entry's
    other keys and comments stay."""
    import optuna

    from sb3_contcontrol.zoo.config import config_file, policy_kwargs_text
    from sb3_contcontrol.zoo.hyperparams_opt import convert_params

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    path = journal(mode, algo, task, folder)
    storage = journal_storage(path)
    study = optuna.load_study(study_name=f"{mode}__{algo}__{task}", storage=storage)
    best = study.best_trial
    validation = study.user_attrs.get("validation")
    if validation is not None:
        best = None if validation["chosen"] == SHIPPED else study.trials[int(validation["chosen"])]
    file = file or config_file(algo, mode)
    lines = file.read_text().splitlines()
    start = lines.index(f"{task}:")
    end = next((i for i in range(start + 1, len(lines)) if not lines[i].strip()), len(lines))
    # The one-line mark of an entry (and the marks' older, longer forms, which it replaces).
    marks = (
        "  # Tuned",
        "  # Kept",
        "  # Study",
        "  # best of",
        "  # trial",
        "  # (trial",
        "  # Command",
        "  # Chosen",
    )
    marks += ("  # (the top", "  # its search space", "  # one of its trials)")
    body = [line for line in lines[start + 1 : end] if not line.startswith(marks)]
    shown = f"benchmarks/studies/{folder or mode}/{algo}__{task}.log.gz"
    chosen_by = f", chosen on tuning seeds {_seed_range(validation['seeds'])}" if validation is not None else ""
    record = "; experiments/optuna-studies.md"
    # The queued shipped trial is "kept" only while the file still holds it: an entry written since
    # (an earlier apply) is replaced by the trial's values like any other chosen trial's.
    still_shipped = best is not None and "shipped" in best.user_attrs and _holds(file, task, algo, mode, best.params)
    source = f"study {study.study_name} ({shown})"
    counted = sum(trial.state != optuna.trial.TrialState.FAIL for trial in study.trials)  # as --max-total-trials
    if best is None:  # the file's entry, not one of the study's trials, validated best
        mark = f"  # Kept: these settings validated above the top trials of {source}{chosen_by}{record}"
    elif still_shipped:
        mark = f"  # Kept: trial {best.number} of {counted} of {source} is these settings{chosen_by}{record}"
    else:
        mark = f"  # Tuned: trial {best.number} of {counted} of {source}, values to 4 digits{chosen_by}{record}"
        values = convert_params(best.params)
        policy_kwargs = values.pop("policy_kwargs")
        index = {line.split(":")[0].strip(): i for i, line in enumerate(body) if line.startswith("  ") and not
                 line.startswith("    ") and ":" in line}  # fmt: skip
        new_lines = {key: f"  {key}: {_yaml_value(value)}" for key, value in values.items()}
        new_lines["policy_kwargs"] = f'  policy_kwargs: "{policy_kwargs_text(policy_kwargs, ".4g")}"'
        for key, line in new_lines.items():
            if key in index:
                body[index[key]] = line
            else:  # before policy_kwargs (or env_kwargs, or at the end)
                anchor = index.get("policy_kwargs", index.get("env_kwargs", len(body)))
                body.insert(anchor, line)
                index = {k: (i + 1 if i >= anchor else i) for k, i in index.items()}
    lines[start + 1 : end] = [mark, *body]
    text = "\n".join(lines) + "\n"
    tmp = file.with_suffix(".tmp")
    tmp.write_text(text)
    tmp.replace(file)  # atomic: the file is never half-written
    if best is None:
        return f"{file}: {task} kept (its settings validated best)"
    kept = " (the shipped settings, kept)" if still_shipped else ""
    return f"{file}: {task} <- trial {best.number} ({best.value:.1f}){kept}"


def _seed_range(seeds: list[int]) -> str:
    """``101-106`` for consecutive seeds, else the seeds listed."""
    seeds = sorted(seeds)
    if seeds == list(range(seeds[0], seeds[-1] + 1)) and len(seeds) > 2:
        return f"{seeds[0]}-{seeds[-1]}"
    return " ".join(str(seed) for seed in seeds)


def _holds(file: Path, task: str, algo: str, mode: str, params: dict[str, Any]) -> bool:
    """Whether the file's entry is these trial values (read back through the sampler's inverse)."""
    from sb3_contcontrol.zoo.config import load_entry
    from sb3_contcontrol.zoo.hyperparams_opt import shipped_params

    try:
        current = shipped_params(load_entry(file, task), algo, online=mode == "thesis")
    except ValueError:  # the entry is outside the search space: not the trial's
        return False
    params = {"activation_fn": "tanh", **params}  # a trial from before the space had units kept the default, tanh
    if "exploration_std" in params:  # and one from before it had σ's schedule ran σ constant
        params = {"exploration_schedule": "constant", **params}
    # A key the trial lacks (it entered the space later, as improve_toward did) runs with the file's
    # value, so it cannot tell them apart; a key the file lacks can.
    if not set(params) <= set(current):
        return False
    for name, value in params.items():
        if isinstance(value, float) and isinstance(current[name], (int, float)):
            held = current[name]
            if name == "one_minus_gamma":  # the file holds γ to 4 digits, which leaves 1 - γ far fewer
                value, held = 1.0 - value, 1.0 - held
            if not math.isclose(value, held, rel_tol=1e-3):
                return False
        elif current[name] != value:
            return False
    return True


def validate(
    mode: str, algo: str, task: str, top: int, seeds: list[int], steps: int, jobs: int = 1, folder: str | None = None
) -> tuple[int | str, dict[int | str, float]]:
    """Train the study's ``top`` best trials (and the queued shipped and enqueued settings) again on other tuning
    seeds, ``benchmarks.learning``'s protocol (10 greedy episodes), and choose the trial with the best
    mean final score (on the cart pole, whose target counts solved runs: the most runs solved, then
    the best mean): one tuning seed per trial favours the lucky trial (docs/benchmarks.md). The runs are kept in
    ``benchmarks/studies/MODE/ALGO__TASK.validation.jsonl`` (a finished run is not run again) and the
    choice in the study's user attribute ``validation``, which :func:`apply_best` then follows.

    When the search space cannot express the file's entry (no trial was queued for it), the entry
    runs as it is, as candidate ``"shipped"``: a study never replaces settings that validate better.

    :return: the chosen trial's number (or ``"shipped"``) and each candidate's mean score
    """
    import optuna

    from benchmarks import learning
    from benchmarks.configs import THESIS_METHODS
    from benchmarks.scoring import CART_POLE_TASKS
    from sb3_contcontrol.zoo.config import config_file, policy_kwargs_text
    from sb3_contcontrol.zoo.hyperparams_opt import convert_params

    if any(seed < TUNING_SEED for seed in seeds):
        raise ValueError(f"validation seeds {seeds}: tuning seeds are {TUNING_SEED} and up (0-9 are for evaluation)")
    method = next(name for name, zoo_name in THESIS_METHODS.items() if zoo_name == algo)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    path = journal(mode, algo, task, folder)
    storage = journal_storage(path)
    study = optuna.load_study(study_name=f"{mode}__{algo}__{task}", storage=storage)
    complete = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    candidates = sorted(complete, key=lambda t: t.value, reverse=True)[:top]
    # The file's entry competes too: as the trial that holds it (the queued shipped settings, or the
    # trial an earlier apply wrote), else run as it is. The queued shipped settings compete as well, and
    # so does a point queued with --enqueue (a probe's, whose one run on seed 100 may have been unlucky).
    file = config_file(algo, mode)
    holding = [t for t in complete if _holds(file, task, algo, mode, t.params)]
    queued = [t for t in complete if t in holding or "shipped" in t.user_attrs or "enqueued" in t.user_attrs]
    candidates += [t for t in queued if t not in candidates]
    entry_as_is = not holding
    out = path.with_suffix(".validation.jsonl")
    done = {learning.key(record) for record in learning.load(out)}
    plan = []
    counted: dict[int | str, set] = {}  # each candidate's runs that count: these seeds, its settings as they are now
    for trial in candidates:
        overrides = convert_params(trial.params)
        if any(isinstance(value, type) for value in overrides["policy_kwargs"].values()):
            # An activation class: as the files write it, dict(...) text (trials without one keep the
            # plain dict, the form their validation runs were recorded under).
            overrides["policy_kwargs"] = policy_kwargs_text(overrides["policy_kwargs"])
        overrides = json.loads(json.dumps(overrides))
        keys = {seed: learning.planned_key(method, task, seed, steps, mode, overrides) for seed in seeds}
        counted[trial.number] = set(keys.values())
        plan += [(trial.number, overrides, seed) for seed, key in keys.items() if key not in done]
    if entry_as_is:  # an entry since replaced does not count
        keys = {seed: learning.planned_key(method, task, seed, steps, mode, None) for seed in seeds}
        counted[SHIPPED] = set(keys.values())
        plan += [(SHIPPED, None, seed) for seed, key in keys.items() if key not in done]
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = {
            pool.submit(learning.run_one, method, task, seed, steps, 10, overrides, mode): number
            for number, overrides, seed in plan
        }
        for future in as_completed(futures):
            learning.append(out, {**future.result(), "trial": futures[future]})
    # A trial's older runs under other settings (the file changed a key the trial does not set) or on
    # other seeds do not count.
    records = [record for record in learning.load(out) if record.get("steps") == steps]
    means: dict[int | str, float] = {
        number: float(np.mean([r["final_score"] for r in records if r["trial"] == number and learning.key(r) in keys]))
        for number, keys in counted.items()
    }
    attributes = {"top": top, "seeds": seeds, "steps": steps, "means": means}
    if task in CART_POLE_TASKS:  # its target counts solved runs: the most seeds solved first, then the mean
        solved = {number: _solved_share(records, number, counted[number]) for number in means}
        chosen = max(means, key=lambda number: (solved[number], means[number]))
        attributes["solved"] = solved
    else:
        chosen = max(means, key=lambda number: means[number])
    study.set_user_attr("validation", {**attributes, "chosen": chosen})
    return chosen, means


def _solved_share(records: list[dict], number: int | str, counted: set) -> float:
    """The share of a candidate's validation runs that solved the task (``counted``: the keys that count)."""
    from benchmarks import learning

    runs = [r for r in records if r["trial"] == number and learning.key(r) in counted]
    return float(np.mean([bool(r.get("solved")) for r in runs]))


def main(argv: list[str] | None = None) -> None:
    from benchmarks.learning import assignment

    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algos", nargs="+", default=list(THESIS_ALGOS), choices=THESIS_ALGOS)
    parser.add_argument(
        "--tasks",
        nargs="+",
        default=list(THESIS_TASKS),
        choices=[*THESIS_TASKS, *STANDARD_TASKS],
        help="the thesis's tasks (default), or the standard suite's (their studies are replay mode's, --mode replay)",
    )
    parser.add_argument("--mode", default="thesis", choices=["thesis", "replay"])
    parser.add_argument("--trials", type=int, default=24, help="trials in all, per study")
    parser.add_argument("--steps", type=int, default=100_000, help="steps per trial")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="studies at once")
    parser.add_argument("--logs", type=Path, default=Path("results/tune-logs"), help="the zoo's log folder")
    parser.add_argument("--summary", action="store_true", help="only print the best trial of each study")
    parser.add_argument("--apply", action="store_true", help="write each finished study's best trial into its file")
    parser.add_argument("--validate", type=int, metavar="K", help="train each study's K best trials on more seeds")
    parser.add_argument("--validation-seeds", type=int, nargs="+", default=[101, 102, 103])
    parser.add_argument(
        "--folder", help="the journals' folder under benchmarks/studies/ (default: the mode's), for a study kept apart"
    )
    parser.add_argument(
        "--pruner", default="median", choices=["median", "none"], help="the zoo's pruner (none: every trial runs out)"
    )
    parser.add_argument(
        "--enqueue",
        nargs="+",
        type=assignment,
        metavar="NAME=JSON",
        help="queue the file's settings with these raw values first",
    )
    args = parser.parse_args(argv)
    try:
        _run(args)
    finally:
        for task in args.tasks:
            for algo in args.algos:
                pack(STUDIES / (args.folder or args.mode) / f"{algo}__{task}.log")


def _run(args: argparse.Namespace) -> None:
    if args.enqueue:
        values = dict(args.enqueue)
        for task in args.tasks:
            for algo in args.algos:
                path = prepare(args.mode, algo, task, args.trials, args.folder)  # the file's settings stay first
                print(f"{args.mode} {algo} {task}: queued {enqueue(path, args.mode, algo, task, values)}", flush=True)
    if args.validate:
        for task in args.tasks:
            for algo in args.algos:
                if journal(args.mode, algo, task, args.folder).exists():
                    chosen, means = validate(
                        args.mode, algo, task, args.validate, args.validation_seeds, args.steps, args.jobs, args.folder
                    )
                    shown = ", ".join(f"trial {number}: {mean:.3f}" for number, mean in means.items())
                    print(f"{args.mode} {algo} {task}: chose trial {chosen} ({shown})", flush=True)
        if not args.apply:
            return
    if args.apply:
        for task in args.tasks:
            for algo in args.algos:
                if journal(args.mode, algo, task, args.folder).exists():
                    print(apply_best(args.mode, algo, task, folder=args.folder))
        return
    if not args.summary:
        studies = [(algo, task) for task in args.tasks for algo in args.algos]

        def one(study: tuple[str, str], start: Start) -> str:
            algo, task = study
            return run_study(
                algo, task, args.mode, args.trials, args.steps, args.logs, args.folder, args.pruner, start=start
            )

        def stopped(study: tuple[str, str]) -> None:
            stale = fail_stale_trials(journal(args.mode, *study, args.folder))
            if stale:
                print(f"{args.mode} {study[0]} {study[1]}: stopped, {stale} running trial(s) marked failed", flush=True)

        run_processes(studies, one, args.jobs, stopped)  # main() packs the journals, stopped or not
    print(summary())


if __name__ == "__main__":
    main()
