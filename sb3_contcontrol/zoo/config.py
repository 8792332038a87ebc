"""The shipped hyperparameter files and the checks rl-zoo3 does not make.

One file per algorithm name in rl-zoo3's format (a top-level key per env id), in
``sb3_contcontrol/hyperparams/``: ``thesis/`` (the default: the thesis's online learning),
``replay/`` (SB3's replay buffer, Adam, target networks) and ``baselines/`` (SB3's DDPG and
TD3, sb3-contrib's TQC, with the same networks, for the benchmark). The zoo reads these files
itself; this module adds what it lacks: an error that names the file, the env and the key
before any training starts, instead of a stack trace from inside the zoo or torch.
"""

import ast
import inspect
from pathlib import Path
from typing import Any

HYPERPARAMS = Path(__file__).resolve().parent.parent / "hyperparams"
MODES = ("thesis", "replay")

# The seven variants of the thesis's four methods: the zoo's ``--algo`` names.
THESIS_ALGOS = ("wf", "adhdp", "adhdp-delayed", "ia", "ia-delayed", "cai", "cai-var")
BASELINE_ALGOS = ("ddpg", "td3", "tqc")

# Keys that rl-zoo3's ExperimentManager consumes itself instead of passing them to the constructor.
ZOO_KEYS = frozenset(
    {
        "n_timesteps",
        "policy",
        "policy_kwargs",
        "n_envs",
        "normalize",
        "env_wrapper",
        "vec_env_wrapper",
        "env_kwargs",
        "frame_stack",
        "monitor_kwargs",
        "callback",
        "noise_type",
        "noise_std",
        "replay_buffer_class",
        "replay_buffer_kwargs",
    }
)


class ConfigError(ValueError):
    """A bad hyperparameter file or entry, reported before any training starts."""


def config_file(algo: str, mode: str = "thesis") -> Path:
    """The shipped file of ``algo`` (one of :data:`THESIS_ALGOS` or :data:`BASELINE_ALGOS`) in ``mode``."""
    if algo in BASELINE_ALGOS:
        return HYPERPARAMS / "baselines" / f"{algo}.yml"
    if algo not in THESIS_ALGOS:
        raise ConfigError(f"unknown algo {algo!r}: expected one of {[*THESIS_ALGOS, *BASELINE_ALGOS]}")
    if mode not in MODES:
        raise ConfigError(f"unknown mode {mode!r}: expected one of {list(MODES)}")
    return HYPERPARAMS / mode / f"{algo}.yml"


def shown(path: Path | str) -> str:
    """A file's path as errors and records show it: relative to the folder that holds the package
    when it is a shipped file, else to the working directory when inside it."""
    path = Path(path).resolve()
    for root in (HYPERPARAMS.parent.parent, Path.cwd()):
        if path.is_relative_to(root):
            return str(path.relative_to(root))
    return str(path)


def load_yaml(path: Path | str) -> dict[str, Any]:
    """A hyperparameter file as a dict of env id to entry, or a ConfigError naming the file."""
    import yaml

    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{shown(path)}: no such hyperparameter file")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise ConfigError(f"{shown(path)}: malformed YAML: {error}") from error
    if not isinstance(data, dict) or not all(isinstance(entry, dict) for entry in data.values()):
        raise ConfigError(f"{shown(path)}: expected a mapping of env ids to mappings of hyperparameters")
    return data


def load_entry(path: Path | str, env_id: str) -> dict[str, Any]:
    """The entry of ``env_id`` in the file (rl-zoo3 also falls back on a ``default`` entry)."""
    entries = load_yaml(path)
    if env_id in entries:
        return dict(entries[env_id])
    if "default" in entries:
        return dict(entries["default"])
    raise ConfigError(f"{shown(path)}: no entry for env {env_id!r} (the file has {sorted(entries)})")


def parse_policy_kwargs(text: str | dict[str, Any], where: str) -> dict[str, Any]:
    """rl-zoo3's ``"dict(net_arch=[64, 64], activation_fn=nn.Tanh)"``, parsed without eval.

    The zoo evaluates the string as Python; this parser accepts the same literals and ``nn.*``
    names and turns anything else into an error naming the entry.
    """
    if isinstance(text, dict):
        return dict(text)
    try:
        value = _literal(ast.parse(str(text), mode="eval").body)
    except (SyntaxError, ValueError) as error:
        message = f"{where}: policy_kwargs={text!r} is not a dict(...) of literals and nn.* names: {error}"
        raise ConfigError(message) from error
    if not isinstance(value, dict):
        raise ConfigError(f"{where}: policy_kwargs={text!r}: expected a dict(...)")
    return value


def policy_kwargs_text(policy_kwargs: dict[str, Any], float_format: str = "r") -> str:
    """The inverse of :func:`parse_policy_kwargs`: ``dict(...)`` text, classes written as ``nn.*``.

    :param policy_kwargs: the keywords (``activation_fn`` a class of ``torch.nn``)
    :param float_format: how floats are written (``"r"``: exactly; ``".4g"``: to 4 digits)
    :return: the text that rl-zoo3 (and :func:`parse_policy_kwargs`) read back
    """

    def literal(value: Any) -> str:
        if isinstance(value, type):
            return f"nn.{value.__name__}"
        if isinstance(value, float):
            return format(value, float_format) if float_format != "r" else repr(value)
        if isinstance(value, dict) and all(isinstance(key, str) and key.isidentifier() for key in value):
            return keywords(value)  # e.g. net_arch=dict(pi=[64, 64], vf=[128, 128]), as SB3 writes it
        return repr(value)

    def keywords(values: dict[str, Any]) -> str:
        return "dict(" + ", ".join(f"{key}={literal(value)}" for key, value in values.items()) + ")"

    return keywords(policy_kwargs)


def _literal(node: ast.AST) -> Any:
    from torch import nn

    if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "dict" and not node.args:
        return {keyword.arg: _literal(keyword.value) for keyword in node.keywords}
    if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "nn":
        if not hasattr(nn, node.attr):
            raise ValueError(f"nn.{node.attr} does not exist")
        return getattr(nn, node.attr)
    if isinstance(node, ast.List):
        return [_literal(item) for item in node.elts]
    if isinstance(node, ast.Dict):
        return {_literal(k): _literal(v) for k, v in zip(node.keys, node.values, strict=True)}  # type: ignore[arg-type]
    return ast.literal_eval(node)


def constructor_keys(algorithm: type) -> set[str]:
    """Every keyword the algorithm's constructor accepts, following ``**kwargs`` up the classes."""
    keys: set[str] = set()
    for cls in algorithm.__mro__:
        if "__init__" not in vars(cls):
            continue
        parameters = inspect.signature(vars(cls)["__init__"]).parameters
        keys.update(name for name, p in parameters.items() if p.kind is not inspect.Parameter.VAR_KEYWORD)
        if not any(p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters.values()):
            break
    return keys - {"self", "env"}


def check_entry(entry: dict[str, Any], algorithm: type, where: str) -> None:
    """Refuse a key that neither the zoo nor the algorithm takes, and a malformed ``policy_kwargs``."""
    known = constructor_keys(algorithm)
    unknown = sorted(key for key in entry if key not in known and key not in ZOO_KEYS)
    if unknown:
        raise ConfigError(
            f"{where}: {', '.join(map(repr, unknown))}: not a hyperparameter of {algorithm.__name__} "
            f"(it takes {sorted(known - {'policy', '_init_setup_model'})}, and rl-zoo3 reads {sorted(ZOO_KEYS)})"
        )
    if "policy_kwargs" in entry:
        parse_policy_kwargs(entry["policy_kwargs"], where)
    from sb3_contcontrol.common.off_policy import parse_rate

    for name in ("learning_rate", "actor_learning_rate"):
        # The zoo reads any "<word>_<number>" as a linear schedule; only "lin_" means that.
        if isinstance(entry.get(name), str):
            try:
                parse_rate(name, entry[name])
            except ValueError as error:
                raise ConfigError(f"{where}: {error}") from error
