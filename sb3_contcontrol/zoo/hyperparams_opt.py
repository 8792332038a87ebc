"""Optuna samplers for the thesis's methods, in rl-zoo3's shape.

A sampler suggests raw values (``trial.suggest_*``) and returns ``convert_params(trial.params)``;
the converter turns a trial's raw values into constructor keywords, which is what rl-zoo3's
``--trial-id`` uses to train from a finished trial. The search spaces (docs/zoo.md):

every method
    α (``learning_rate``), log-uniform; thesis mode [1e-3, 0.1] (plain SGD), replay mode
    [1e-5, 3e-3] (Adam); constant or decaying linearly to 0 (``lr_schedule``)
    γ = 1 - ``one_minus_gamma``, ``one_minus_gamma`` log-uniform in [0.005, 0.2]
    Gaussian exploration: σ (``exploration_std``) log-uniform in [0.03, 2], constant or decaying
    linearly to 0 from there (``exploration_schedule``; the earlier studies' trials: constant, in [0.03, 0.5]);
    ε-greedy instead: ``exploration_final_eps`` log-uniform in [0.001, 0.1] and
    ``exploration_fraction`` in [0.1, 1] (ε decays exponentially from 1)
    ``net_arch``: one of [32], [64], [128], [64, 64] (thesis mode) or [64, 64], [256, 256],
    [400, 300] (replay mode); for CAI and CACLA+Var the actor's only (below)
    ``reward_scale`` log-uniform in [0.1, 300] (the value scale, see docs/common.md)
    the hidden units' ``activation_fn`` tanh or relu
    replay mode: ``batch_size`` 2^5 .. 2^9, ``tau`` log-uniform in [0.001, 0.05]
the methods with an actor (all but Wire Fitting)
    β/α (``actor_rate_ratio``) log-uniform in [0.01, 1]; β follows α's schedule
CAI and CACLA+Var
    ``improve_toward`` executed or sampled (the actor's target action, before or after the clip)
    ``critic_net_arch``: the critic's hidden sizes, drawn apart from the actor's: thesis mode's
    sizes and [128, 128], or replay mode's (trials from before the key gave both networks ``net_arch``)
CACLA+Var
    ``variance_rate`` (β_v) log-uniform in [1e-4, 0.1]
Wire Fitting
    ``n_wires`` in 3 .. 15, ``smoothing`` (c) log-uniform in [1e-3, 1], ``relative_smoothing``
    (c in units of the wires' spread) or not, ``advantage_scaling`` (k) log-uniform in [0.1, 1];
    thesis mode: ``online_target_tau`` none, 0.001 or 0.01
Interpolating Actors
    ``interpolation_points`` in 2 .. 7, ``weight_function`` exp or square,
    ``actor_rule`` normalized (eq. 3.7) or gradient (eq. 3.6)

The sampled ``policy_kwargs`` keys replace the file's; a key the space does not search (ADHDP's
``actor_output``, say) stays the file's in every trial, when the sampler is given the file's
``policy_kwargs`` (``python -m sb3_contcontrol.zoo train`` gives them). rl-zoo3's own samplers
replace the file's ``policy_kwargs`` whole.
"""

from collections.abc import Callable
from functools import partial
from typing import Any

import optuna

NET_ARCHS = {
    "32": [32],
    "64": [64],
    "128": [128],
    "64x64": [64, 64],
    "128x128": [128, 128],
    "256x256": [256, 256],
    "400x300": [400, 300],
}
ACTIVATIONS = {"tanh": "Tanh", "relu": "ReLU"}  # names in torch.nn
THESIS_NET_ARCHS = ("32", "64", "128", "64x64")
REPLAY_NET_ARCHS = ("64x64", "256x256", "400x300")
THESIS_CRITIC_NET_ARCHS = (*THESIS_NET_ARCHS, "128x128")  # CAI's state-value critic (experiments/cai-obstacle.md)
CRITIC_APART = ("cai", "cai-var")  # the algorithms whose critic the space sizes apart from the actor


def convert_params(params: dict[str, Any], policy_kwargs: dict[str, Any] | None = None) -> dict[str, Any]:
    """A trial's raw values (``trial.params``) as constructor keywords.

    :param policy_kwargs: the file's ``policy_kwargs``: the keys the trial did not sample stay these
    """
    fixed = dict(policy_kwargs or {})
    params = dict(params)
    hyperparams: dict[str, Any] = {}
    linear = params.pop("lr_schedule", "constant") == "linear"
    learning_rate = params.pop("learning_rate")
    hyperparams["learning_rate"] = f"lin_{learning_rate}" if linear else learning_rate
    if "actor_rate_ratio" in params:
        actor_learning_rate = learning_rate * params.pop("actor_rate_ratio")
        hyperparams["actor_learning_rate"] = f"lin_{actor_learning_rate}" if linear else actor_learning_rate
    hyperparams["gamma"] = 1 - params.pop("one_minus_gamma")
    if "batch_size_pow" in params:
        hyperparams["batch_size"] = 2 ** params.pop("batch_size_pow")
    net_arch: Any = NET_ARCHS[params.pop("net_arch")]
    if "critic_net_arch" in params:  # CAI's critic, sized apart (SB3's dict(pi=..., vf=...))
        critic = NET_ARCHS[params.pop("critic_net_arch")]
        net_arch = net_arch if critic == net_arch else {"pi": net_arch, "vf": critic}
    policy_kwargs: dict[str, Any] = {"net_arch": net_arch}
    for name in ("n_wires", "smoothing", "relative_smoothing", "interpolation_points", "weight_function"):
        if name in params:
            policy_kwargs[name] = params.pop(name)
    if "activation_fn" in params:
        from torch import nn

        policy_kwargs["activation_fn"] = getattr(nn, ACTIVATIONS[params.pop("activation_fn")])
    hyperparams["policy_kwargs"] = {**fixed, **policy_kwargs}
    if params.pop("exploration_schedule", "constant") == "linear":  # a trial from before the key: constant
        hyperparams["exploration_std"] = f"lin_{params.pop('exploration_std')}"
    hyperparams.update(params)  # exploration_std or the ε schedule, reward_scale, tau, variance_rate, actor_rule, ...
    return hyperparams


def sample_params(
    trial: optuna.Trial,
    n_actions: int,
    n_envs: int,
    additional_args: dict,
    algo: str = "cai",
    online: bool = True,
    exploration: str | None = "gaussian",
    policy_kwargs: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """rl-zoo3's sampler signature; ``algo``, ``online``, ``exploration`` and the file's ``policy_kwargs`` are
    bound by :func:`sampler`."""
    if online:
        trial.suggest_float("learning_rate", 1e-3, 0.1, log=True)
    else:
        trial.suggest_float("learning_rate", 1e-5, 3e-3, log=True)
    trial.suggest_categorical("lr_schedule", ["constant", "linear"])
    if algo != "wf":
        trial.suggest_float("actor_rate_ratio", 0.01, 1.0, log=True)
    trial.suggest_float("one_minus_gamma", 0.005, 0.2, log=True)
    if exploration == "gaussian":
        trial.suggest_float("exploration_std", 0.03, 2.0, log=True)
        trial.suggest_categorical("exploration_schedule", ["constant", "linear"])
    elif exploration == "epsilon_greedy":
        trial.suggest_float("exploration_final_eps", 0.001, 0.1, log=True)
        trial.suggest_float("exploration_fraction", 0.1, 1.0)
    trial.suggest_categorical("net_arch", list(THESIS_NET_ARCHS if online else REPLAY_NET_ARCHS))
    trial.suggest_float("reward_scale", 0.1, 300.0, log=True)
    trial.suggest_categorical("activation_fn", list(ACTIVATIONS))
    if not online:
        trial.suggest_int("batch_size_pow", 5, 9)
        trial.suggest_float("tau", 0.001, 0.05, log=True)
    if algo in ("cai", "cai-var"):
        trial.suggest_categorical("improve_toward", ["executed", "sampled"])
    if algo in CRITIC_APART:
        trial.suggest_categorical("critic_net_arch", list(THESIS_CRITIC_NET_ARCHS if online else REPLAY_NET_ARCHS))
    if algo == "cai-var":
        trial.suggest_float("variance_rate", 1e-4, 0.1, log=True)
    if algo == "wf":
        trial.suggest_int("n_wires", 3, 15)
        trial.suggest_float("smoothing", 1e-3, 1.0, log=True)
        trial.suggest_categorical("relative_smoothing", [False, True])
        trial.suggest_float("advantage_scaling", 0.1, 1.0, log=True)
        if online:
            trial.suggest_categorical("online_target_tau", [None, 0.001, 0.01])
    if algo in ("ia", "ia-delayed"):
        trial.suggest_int("interpolation_points", 2, 7)
        trial.suggest_categorical("weight_function", ["exp", "square"])
        trial.suggest_categorical("actor_rule", ["normalized", "gradient"])
    return convert_params(trial.params, policy_kwargs)


def sampler(
    algo: str, online: bool = True, exploration: str | None = "gaussian", policy_kwargs: dict[str, Any] | None = None
) -> Callable[..., dict[str, Any]]:
    """The sampler of one algorithm name, for one mode and exploration (rl-zoo3 passes neither), keeping the
    keys of the file's ``policy_kwargs`` that the space does not search."""
    return partial(sample_params, algo=algo, online=online, exploration=exploration, policy_kwargs=policy_kwargs)


def _defaults(cls: type) -> dict[str, Any]:
    """The keyword defaults of ``cls``'s constructor, following ``**kwargs`` up the classes."""
    import inspect

    defaults: dict[str, Any] = {}
    for klass in cls.__mro__:
        if "__init__" not in vars(klass):
            continue
        parameters = inspect.signature(vars(klass)["__init__"]).parameters
        for name, parameter in parameters.items():
            if parameter.default is not inspect.Parameter.empty:
                defaults.setdefault(name, parameter.default)
        if not any(p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters.values()):
            break
    return defaults


def shipped_params(
    entry: dict[str, Any], algo: str, online: bool = True, exploration: str | None = "gaussian"
) -> dict[str, Any]:
    """The inverse of :func:`convert_params`: a file entry as a trial's raw values, so that a study
    can start from the shipped settings (``study.enqueue_trial``). Keys the sampler does not search
    stay the file's in every trial; a value the search space cannot express raises ValueError.

    :param entry: the file's entry (``load_entry``)
    :param algo: the algorithm name
    :param online: thesis mode's search space (False: replay mode's)
    :param exploration: the sampler's exploration
    :return: the raw values, named as :func:`sample_params` names them
    """
    from torch import nn

    from sb3_contcontrol.zoo import ALGORITHMS
    from sb3_contcontrol.zoo.config import parse_policy_kwargs

    algorithm = ALGORITHMS[algo]
    defaults = {**_defaults(algorithm), **entry}
    policy = algorithm.policy_aliases[entry.get("policy", "MlpPolicy")]
    policy_kwargs = parse_policy_kwargs(entry.get("policy_kwargs", "dict()"), algo)
    policy_defaults = {**_defaults(policy), **policy_kwargs}

    def rate(value: Any, name: str) -> tuple[float, str]:
        if isinstance(value, str) and value.startswith("lin_"):
            return float(value[4:]), "linear"
        if isinstance(value, (int, float)):
            return float(value), "constant"
        raise ValueError(f"{name}={value!r}: the search space has constant and lin_ schedules only")

    params: dict[str, Any] = {}
    params["learning_rate"], params["lr_schedule"] = rate(defaults["learning_rate"], "learning_rate")
    if algo != "wf":
        actor = defaults.get("actor_learning_rate")
        if actor is None:
            params["actor_rate_ratio"] = 1.0
        else:
            value, schedule = rate(actor, "actor_learning_rate")
            if schedule != params["lr_schedule"]:
                raise ValueError("actor_learning_rate: the search space gives β the schedule of α")
            params["actor_rate_ratio"] = value / params["learning_rate"]
    params["one_minus_gamma"] = 1 - float(defaults["gamma"])
    if exploration == "gaussian":
        params["exploration_std"], params["exploration_schedule"] = rate(defaults["exploration_std"], "exploration_std")
    elif exploration == "epsilon_greedy":
        params["exploration_final_eps"] = float(defaults["exploration_final_eps"])
        params["exploration_fraction"] = float(defaults["exploration_fraction"])
    archs = {tuple(value): key for key, value in NET_ARCHS.items()}
    net_arch = policy_defaults.get("net_arch") or ()
    actor, critic = (net_arch.get("pi"), net_arch.get("vf")) if isinstance(net_arch, dict) else (net_arch, net_arch)
    if isinstance(net_arch, dict) and algo not in CRITIC_APART:
        raise ValueError(f"net_arch={net_arch!r}: the search space sizes the critic apart for CAI only")
    for name, sizes in (("net_arch", actor), ("critic_net_arch", critic)):
        if tuple(sizes or ()) not in archs:
            raise ValueError(f"{name}={list(sizes or ())!r} is not one of {list(NET_ARCHS.values())}")
        if name == "net_arch" or algo in CRITIC_APART:
            params[name] = archs[tuple(sizes)]
    params["reward_scale"] = float(defaults["reward_scale"])
    names = {getattr(nn, name): key for key, name in ACTIVATIONS.items()}
    activation = policy_defaults["activation_fn"]
    if "activation_fn" not in policy_kwargs and not online and getattr(algorithm, "replay_activation_fn", None):
        activation = algorithm.replay_activation_fn  # the algorithm's replay-mode units (ADHDP: ReLU)
    if activation not in names:
        raise ValueError(f"activation_fn={activation!r} is not one of {list(ACTIVATIONS)}")
    params["activation_fn"] = names[activation]
    policy_keys = {"net_arch", "activation_fn"}
    if not online:
        batch_size = int(defaults["batch_size"])
        if batch_size & (batch_size - 1):
            raise ValueError(f"batch_size={batch_size}: the search space has powers of 2 only")
        params["batch_size_pow"] = batch_size.bit_length() - 1
        params["tau"] = float(defaults["tau"])
    if algo in ("cai", "cai-var"):
        params["improve_toward"] = str(defaults["improve_toward"])
    if algo == "cai-var":
        params["variance_rate"] = float(defaults["variance_rate"])
    if algo == "wf":
        policy_keys |= {"n_wires", "smoothing", "relative_smoothing"}
        params["n_wires"] = int(policy_defaults["n_wires"])
        params["smoothing"] = float(policy_defaults["smoothing"])
        params["relative_smoothing"] = bool(policy_defaults["relative_smoothing"])
        params["advantage_scaling"] = float(defaults["advantage_scaling"])
        if online:
            params["online_target_tau"] = defaults["online_target_tau"]
    if algo in ("ia", "ia-delayed"):
        policy_keys |= {"interpolation_points", "weight_function"}
        params["interpolation_points"] = int(policy_defaults["interpolation_points"])
        params["weight_function"] = str(policy_defaults["weight_function"])
        params["actor_rule"] = str(defaults["actor_rule"])
    lost = sorted(set(policy_kwargs) - policy_keys)
    if lost:
        raise ValueError(f"policy_kwargs {lost}: a trial's sampled policy_kwargs would drop them")
    return params
