"""The thesis's methods in rl-zoo3: train, tune with Optuna, enjoy and record a video.

    python -m sb3_contcontrol.zoo train --algo cai --env ThesisCartPole-v0
    python -m sb3_contcontrol.zoo train --algo cai --env ThesisTracking-v0 -optimize --n-trials 20 -n 20000
    python -m sb3_contcontrol.zoo enjoy --algo cai --env ThesisCartPole-v0 --no-render
    python -m sb3_contcontrol.zoo record_video --algo cai --env ThesisCartPole-v0 -n 1000

Nothing in rl-zoo3 is patched: :func:`register` adds the seven algorithm names to the zoo's own
tables (``rl_zoo3.utils.ALGOS``, ``rl_zoo3.hyperparams_opt.HYPERPARAMS_SAMPLER`` and
``HYPERPARAMS_CONVERTER``) before its argument parser runs, and ``train`` reads the shipped
file of the algorithm (:func:`~sb3_contcontrol.zoo.config.config_file`) unless ``--conf-file``
is given. :func:`build_model` is the one way to build a model from a file, through the zoo's
own ``ExperimentManager``; the benchmark harness uses it too.
"""

import argparse
import contextlib
import io
from functools import partial
from pathlib import Path
from typing import Any

try:
    from rl_zoo3 import hyperparams_opt as zoo_hyperparams_opt
    from rl_zoo3.exp_manager import ExperimentManager
    from rl_zoo3.utils import ALGOS
except ImportError as error:  # pragma: no cover - depends on the installation
    raise ImportError("sb3_contcontrol.zoo needs rl-zoo3: pip install 'sb3-contcontrol[zoo]'") from error

from sb3_contcontrol import ADHDP, CAI, InterpolatingActors, WireFitting
from sb3_contcontrol.zoo.config import (
    BASELINE_ALGOS,
    MODES,
    THESIS_ALGOS,
    ConfigError,
    check_entry,
    config_file,
    load_entry,
    shown,
)
from sb3_contcontrol.zoo.hyperparams_opt import convert_params, sampler

ALGORITHMS: dict[str, type] = {
    "wf": WireFitting,
    "adhdp": ADHDP,
    "adhdp-delayed": ADHDP,
    "ia": InterpolatingActors,
    "ia-delayed": InterpolatingActors,
    "cai": CAI,
    "cai-var": CAI,
}

__all__ = [
    "ALGORITHMS",
    "BASELINE_ALGOS",
    "MODES",
    "THESIS_ALGOS",
    "ConfigError",
    "build_model",
    "config_file",
    "register",
]


def register(
    online: bool = True, exploration: str | None = "gaussian", policy_kwargs: dict[str, Any] | None = None
) -> None:
    """Add the seven algorithm names to rl-zoo3's tables; the samplers search ``online``'s ranges
    (thesis mode, or replay mode when False) and ``exploration``'s parameters, and keep the keys of
    ``policy_kwargs`` (the file's) that they do not search, as do the converters."""
    for algo, algorithm in ALGORITHMS.items():
        ALGOS[algo] = algorithm
        zoo_hyperparams_opt.HYPERPARAMS_SAMPLER[algo] = sampler(algo, online, exploration, policy_kwargs)
        zoo_hyperparams_opt.HYPERPARAMS_CONVERTER[algo] = partial(convert_params, policy_kwargs=policy_kwargs)


def _algorithm(algo: str) -> type:
    if not all(ALGOS.get(name) is algorithm for name, algorithm in ALGORITHMS.items()):
        register()  # only when missing: registering again would put thesis mode's samplers back
    if algo not in ALGOS:
        raise ConfigError(f"unknown algo {algo!r}: the thesis's methods are {list(THESIS_ALGOS)}")
    return ALGOS[algo]


def build_model(
    algo: str,
    env_id: str,
    config: Path | str | None = None,
    seed: int = 0,
    hyperparams: dict[str, Any] | None = None,
    n_timesteps: int | None = None,
    tensorboard_log: str | None = None,
    verbose: int = 0,
    device: str = "auto",
) -> tuple[Any, ExperimentManager]:
    """The model of ``algo`` on ``env_id`` from a hyperparameter file, as ``rl_zoo3.train`` builds it.

    The file's entry is checked first (a ConfigError names the file, the env and the key), then
    read, converted (schedules, ``policy_kwargs``, wrappers, action noise) and the env made by
    rl-zoo3's ``ExperimentManager``, without its log folder or evaluation callback.

    :param algo: an rl-zoo3 algorithm name (the seven of :data:`THESIS_ALGOS` or the zoo's own)
    :param env_id: the Gymnasium env id (its entry in the file)
    :param config: the hyperparameter file; None: the algorithm's shipped thesis-mode file
    :param seed: seed of the env and the model
    :param hyperparams: overrides of the file's values, as the zoo's ``-params``
    :param n_timesteps: the run's budget (None: the file's ``n_timesteps``); linear schedules span it
    :param tensorboard_log: TensorBoard folder (the zoo adds the env id to it), None for none
    :param verbose: the model's verbosity
    :param device: the torch device
    :return: the model and the ExperimentManager that read the file
    """
    algorithm = _algorithm(algo)
    path = Path(config) if config is not None else config_file(algo)
    where = f"{shown(path)}: {env_id}"
    entry = {**load_entry(path, env_id), **(hyperparams or {})}
    check_entry(entry, algorithm, where)
    manager = ExperimentManager(
        argparse.Namespace(),
        algo,
        env_id,
        log_folder="logs",
        tensorboard_log=tensorboard_log or "",
        n_timesteps=n_timesteps or -1,
        eval_freq=-1,
        hyperparams=hyperparams,
        seed=seed,
        verbose=0,
        device=device,
        config=str(path),
    )
    try:
        with contextlib.redirect_stdout(io.StringIO()):  # the zoo prints every hyperparameter
            raw, saved = manager.read_hyperparameters()
            converted, manager.env_wrapper, manager.callbacks, manager.vec_env_wrapper = (
                manager._preprocess_hyperparams(raw)
            )
            env = manager.create_envs(manager.n_envs, no_log=True)
            converted = manager._preprocess_action_noise(converted, saved, env)
        model = algorithm(
            env=env, tensorboard_log=manager.tensorboard_log, seed=seed, verbose=verbose, device=device, **converted
        )
    except (TypeError, ValueError, KeyError, AssertionError, RuntimeError, ImportError) as error:
        raise ConfigError(f"{where}: {algorithm.__name__} rejects the hyperparameters: {error}") from error
    return model, manager
