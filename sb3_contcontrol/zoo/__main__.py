"""``python -m sb3_contcontrol.zoo {train,enjoy,record_video} ...``: rl-zoo3's scripts with the
thesis's seven methods registered and their shipped hyperparameter files as the default.

Every option of the zoo's scripts works as documented by rl-zoo3. This front adds to ``train``:

- ``--mode thesis`` (the default: online SGD, as in the thesis) or ``--mode replay`` picks which
  shipped file is read when ``--conf-file`` is not given;
- ``--trial-id`` also takes ``best``, and any trial number (the zoo itself skips trial 0): the
  trial's values are converted by the algorithm's converter and passed on as ``-params``;
- the file's ``env_kwargs`` also shape the evaluation env (the zoo applies them only when they
  come from the command line), so evaluations and Optuna score the task that is trained;
- ``enjoy`` and ``record_video`` look in ``logs/`` (where ``train`` writes) unless ``-f`` says
  otherwise, instead of the zoo's ``rl-trained-agents/`` and the Hugging Face hub;
- ``train`` and ``enjoy`` give torch one thread on the CPU unless ``--num-threads`` is passed (the
  zoo leaves torch's default, one thread per core, which for these small networks is slower, and
  much slower when several runs share the cores), as the benchmark harness does;
- ``-optimize`` on a study that already has trials in ``--storage`` seeds its sampler from ``--seed``
  and the study's trial count, so that a study continued in a new process draws new points (the zoo
  seeds it from ``--seed`` alone, and a study stopped among its random start trials would draw its
  first points again);
- ``-optimize --max-batch-size N`` caps the minibatch the sampler draws (``batch_size_pow``, rl-zoo3's
  and this package's replay-mode samplers) at N, rounded down to a power of two: on a small machine a
  trial at minibatch 2,048 can take hours.
"""

import argparse
import runpy
import sys
from pathlib import Path

import numpy as np
from rl_zoo3.utils import ALGOS, StoreDict

from sb3_contcontrol.zoo import ALGORITHMS, THESIS_ALGOS, ConfigError, build_model, register
from sb3_contcontrol.zoo.config import MODES, config_file, load_entry, parse_policy_kwargs, policy_kwargs_text

SCRIPTS = ("train", "enjoy", "record_video")
USAGE = f"usage: python -m sb3_contcontrol.zoo {{{','.join(SCRIPTS)}}} [rl-zoo3's options]"


def _fail(message: str) -> None:
    print(f"error: {message}", file=sys.stderr)
    raise SystemExit(2)


def _front_parser() -> argparse.ArgumentParser:
    """The few options this front reads itself; everything else goes to the zoo untouched."""
    parser = argparse.ArgumentParser(add_help=False, allow_abbrev=False)
    parser.add_argument("--algo", default="ppo")
    parser.add_argument("--env", default="CartPole-v1")
    parser.add_argument("--mode", default=None)
    parser.add_argument("-conf", "--conf-file", default=None)
    parser.add_argument("-params", "--hyperparams", nargs="+", action=StoreDict, default=None)
    parser.add_argument("--env-kwargs", nargs="+", action=StoreDict, default=None)
    parser.add_argument("--eval-env-kwargs", nargs="+", action=StoreDict, default=None)
    parser.add_argument("-optimize", "--optimize-hyperparameters", action="store_true")
    parser.add_argument("--trial-id", default=None)
    parser.add_argument("--storage", default=None)
    parser.add_argument("--study-name", default=None)
    parser.add_argument("--device", default="auto")
    parser.add_argument("--max-batch-size", default=None)
    parser.add_argument("-h", "--help", action="store_true")
    return parser


def one_thread_on_cpu(argv: list[str]) -> list[str]:
    """``argv`` with ``--num-threads 1`` added when the run is on the CPU and the user gave no thread count."""
    if "--num-threads" in argv:
        return argv
    device = _front_parser().parse_known_args(argv)[0].device
    import torch as th

    on_cpu = device == "cpu" or (device == "auto" and not th.cuda.is_available())
    return [*argv, "--num-threads", "1"] if on_cpu else argv


def _check_algo(algo: str) -> None:
    if algo not in ALGOS:
        _fail(
            f"unknown --algo {algo!r}: the thesis's methods are {', '.join(THESIS_ALGOS)} "
            f"(rl-zoo3's own: {', '.join(name for name in ALGOS if name not in ALGORITHMS)})"
        )


def _without(argv: list[str], flags: tuple[str, ...], values: str = "one") -> list[str]:
    """``argv`` without ``flags`` and their values: ``"one"`` value, or ``"pairs"`` (StoreDict's key:value)."""
    kept, at = [], 0
    while at < len(argv):
        if argv[at] in flags:
            at += 1
            if values == "one":
                at += 1
            else:
                while at < len(argv) and ":" in argv[at] and not argv[at].startswith("--"):
                    at += 1
            continue
        kept.append(argv[at])
        at += 1
    return kept


def _storage(storage: str) -> object:
    """The storage ``--storage`` names, as the zoo opens it: a ``.log`` file is a journal, anything else a URL."""
    import optuna

    if storage.endswith(".log"):
        return optuna.storages.JournalStorage(optuna.storages.journal.JournalFileBackend(storage))
    return storage


def trial_hyperparams(
    storage: str, study_name: str, trial_id: str, algo: str, policy_kwargs: dict | None = None
) -> dict:
    """A finished trial's values (its number, or ``best``) as the algorithm's keywords; ``policy_kwargs``: the
    file's, whose keys the trial did not sample it keeps."""
    import optuna
    from rl_zoo3.hyperparams_opt import HYPERPARAMS_CONVERTER

    try:
        study = optuna.load_study(study_name=study_name, storage=_storage(storage))
        trial = study.best_trial if trial_id == "best" else study.trials[int(trial_id)]
    except (KeyError, ValueError, IndexError) as error:
        raise ConfigError(f"--trial-id {trial_id!r} of study {study_name!r}: {error}") from error
    hyperparams = HYPERPARAMS_CONVERTER[algo](trial.params)
    if isinstance(hyperparams.get("policy_kwargs"), dict):
        hyperparams["policy_kwargs"] = {**(policy_kwargs or {}), **hyperparams["policy_kwargs"]}
    if isinstance(hyperparams.get("policy_kwargs"), dict):  # as text, which the zoo's -params evaluates
        hyperparams["policy_kwargs"] = policy_kwargs_text(hyperparams["policy_kwargs"])
    return hyperparams


def trials_so_far(storage: str | None, study_name: str | None) -> int:
    """How many trials, of any state, the study ``study_name`` has in ``storage`` (a ``.log`` journal, as the
    zoo reads it, or a database URL); 0 when there is no such study yet."""
    import optuna

    if storage is None or study_name is None or (storage.endswith(".log") and not Path(storage).exists()):
        return 0
    try:
        study = optuna.load_study(study_name=study_name, storage=_storage(storage))
    except KeyError:
        return 0
    return len(study.get_trials(deepcopy=False))


def continued_seed(seed: int, trials: int) -> int:
    """The sampler's seed for a study with ``trials`` trials already: ``seed`` itself for a new study, else one
    drawn from both (a 32-bit integer, as the zoo's seeds are)."""
    return seed if trials == 0 else int(np.random.SeedSequence([seed, trials]).generate_state(1)[0])


def _continue_studies() -> None:
    """Make the zoo seed a continued study's sampler with :func:`continued_seed`."""
    from rl_zoo3.exp_manager import ExperimentManager

    create = ExperimentManager._create_sampler
    if getattr(create, "continues_studies", False):
        return

    def create_sampler(self: ExperimentManager, sampler_method: str) -> object:
        seed = self.seed
        self.seed = continued_seed(seed, trials_so_far(self.storage, self.study_name))
        try:
            return create(self, sampler_method)
        finally:
            self.seed = seed

    create_sampler.continues_studies = True  # type: ignore[attr-defined]
    ExperimentManager._create_sampler = create_sampler


class _CappedMinibatch:
    """A trial that draws ``batch_size_pow`` (the samplers' minibatch, 2^k) no higher than ``largest``; every
    other call goes to ``trial``."""

    def __init__(self, trial: object, largest: int, flag: str) -> None:
        self._trial, self._largest, self._flag = trial, largest, flag
        self.capped = False

    def suggest_int(self, name: str, low: int, high: int, *args: object, **kwargs: object) -> int:
        if name == "batch_size_pow":
            if low > self._largest:
                raise ConfigError(f"{self._flag}: the sampler's smallest minibatch is {2**low}")
            high, self.capped = min(high, self._largest), True
        return self._trial.suggest_int(name, low, high, *args, **kwargs)  # type: ignore[attr-defined]

    def __getattr__(self, name: str) -> object:
        return getattr(self._trial, name)


def cap_minibatch(algo: str, max_batch_size: str) -> None:
    """Make ``algo``'s sampler (in rl-zoo3's table) draw minibatches of at most ``max_batch_size`` (rounded down
    to a power of two), checked first on one draw: a bad value, or a sampler that draws no minibatch (thesis
    mode's), stops here with an error."""
    import optuna
    from rl_zoo3 import hyperparams_opt

    flag = f"--max-batch-size {max_batch_size}"
    try:
        largest = int(max_batch_size)
    except ValueError:
        largest = 0
    if largest < 1:
        raise ConfigError(f"{flag}: expected a whole number of samples, 1 or more")
    draw = hyperparams_opt.HYPERPARAMS_SAMPLER[algo]

    def capped(trial: object, *args: object) -> dict:
        return draw(_CappedMinibatch(trial, largest.bit_length() - 1, flag), *args)

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    trial = _CappedMinibatch(optuna.create_study().ask(), largest.bit_length() - 1, flag)
    draw(trial, 1, 1, {"using_her_replay_buffer": False, "her_kwargs": {}})
    if not trial.capped:
        raise ConfigError(
            f"{flag}: the sampler of --algo {algo} draws no minibatch (thesis mode learns from each step)"
        )
    hyperparams_opt.HYPERPARAMS_SAMPLER[algo] = capped


def train(argv: list[str]) -> None:
    front, _ = _front_parser().parse_known_args(argv)
    # The zoo's own options, without this front's --mode and --max-batch-size (and --trial-id, for the
    # thesis's methods).
    zoo_argv = _without(argv, ("--mode", "--max-batch-size"))
    if front.algo in ALGORITHMS:
        zoo_argv = _without(zoo_argv, ("--trial-id",))
    if not front.help:
        _check_algo(front.algo)
        if front.mode is not None and front.mode not in MODES:
            _fail(f"--mode {front.mode!r} is unknown: expected one of {', '.join(MODES)}")
        if front.algo in ALGORITHMS:
            if front.conf_file is not None and front.mode is not None:
                _fail("--mode picks a shipped file: give either --mode or --conf-file, not both")
            if front.conf_file is None:
                front.conf_file = str(config_file(front.algo, front.mode or "thesis"))
                zoo_argv += ["--conf-file", front.conf_file]
            import sb3_contcontrol  # noqa: F401  (registers the envs before the zoo looks them up)

            where = f"{front.conf_file}: {front.env}"
            try:
                if front.trial_id is not None:
                    if front.storage is None or front.study_name is None:
                        _fail("--trial-id needs --storage and --study-name")
                    in_file = load_entry(front.conf_file, front.env).get("policy_kwargs", {})
                    from_trial = trial_hyperparams(
                        front.storage, front.study_name, front.trial_id, front.algo, parse_policy_kwargs(in_file, where)
                    )
                    front.hyperparams = {**from_trial, **(front.hyperparams or {})}
                    zoo_argv = _without(zoo_argv, ("-params", "--hyperparams"), values="pairs")
                    zoo_argv += ["-params", *(f"{k}:{v!r}" for k, v in front.hyperparams.items())]
                entry = {**load_entry(front.conf_file, front.env), **(front.hyperparams or {})}
                register(
                    online=bool(entry.get("online", False)),
                    exploration=entry.get("exploration", "gaussian"),
                    policy_kwargs=parse_policy_kwargs(entry.get("policy_kwargs", {}), where),
                )
                if entry.get("env_kwargs") and front.env_kwargs is None and front.eval_env_kwargs is None:
                    # The zoo evaluates on the file's env_kwargs only when they come from the command
                    # line; pass them on, so that evaluations (and Optuna) see the training task
                    # (on the cart pole: the survival reward, i.e. balanced steps).
                    zoo_argv += ["--eval-env-kwargs", *(f"{k}:{v!r}" for k, v in entry["env_kwargs"].items())]
                # Build the model once, so a bad file or key stops here, before any training.
                model, _ = build_model(front.algo, front.env, front.conf_file, hyperparams=front.hyperparams)
                model.env.close()
            except ConfigError as error:
                _fail(str(error))
        if front.max_batch_size is not None:
            if not front.optimize_hyperparameters:
                _fail("--max-batch-size caps what -optimize samples: give it with -optimize")
            try:
                cap_minibatch(front.algo, front.max_batch_size)
            except ConfigError as error:
                _fail(str(error))
    from rl_zoo3.train import train as zoo_train

    _continue_studies()
    sys.argv = ["python -m sb3_contcontrol.zoo train", *one_thread_on_cpu(zoo_argv)]
    zoo_train()


def _replay_script(name: str, argv: list[str]) -> None:
    """``enjoy`` or ``record_video`` of rl-zoo3 on a saved model, the algorithm name checked first."""
    front, _ = _front_parser().parse_known_args(argv)
    if not front.help:
        _check_algo(front.algo)
    if not {"-f", "--folder"} & set(argv):
        # The zoo looks in rl-trained-agents/ (and then on the Hugging Face hub) by default; the
        # thesis's methods have no agents there, and `train` writes to logs/.
        argv = [*argv, "-f", "logs"]
    if name == "enjoy":
        from rl_zoo3.enjoy import enjoy as zoo_enjoy

        sys.argv = [f"python -m sb3_contcontrol.zoo {name}", *one_thread_on_cpu(argv)]
        zoo_enjoy()
    else:
        sys.argv = [f"python -m sb3_contcontrol.zoo {name}", *argv]
        runpy.run_module("rl_zoo3.record_video", run_name="__main__")  # a script without a main function


def main(argv: list[str] | None = None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] not in SCRIPTS:
        _fail(f"expected a script name, one of {', '.join(SCRIPTS)}\n{USAGE}")
    import sb3_contcontrol  # noqa: F401  (registers the thesis's envs)

    register()
    if argv[0] == "train":
        train(argv[1:])
    else:
        _replay_script(argv[0], argv[1:])


if __name__ == "__main__":
    main()
