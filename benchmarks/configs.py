"""The benchmark grid's vocabulary: methods, tasks, suites, and the YAML hyperparameter files.

Hyperparameters live in ``benchmarks/hyperparams/`` in rl-zoo3's format: one file per
algorithm, one top-level key per env id, with ``n_timesteps``, ``policy``, ``policy_kwargs``
(a ``"dict(...)"`` string), ``env_wrapper``, ``noise_type``/``noise_std`` and ``lin_X``
learning-rate schedules; every other key goes to the algorithm's constructor. The thesis's
methods have one file per mode (``thesis/`` and ``replay/``), SB3's baselines one in
``baselines/``. Variants (delayed, CACLA+Var) and the exploration are the grid's, not the files'.
"""

import ast
import hashlib
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

HYPERPARAMS = Path(__file__).parent / "hyperparams"

# name: (algorithm file stem, the variant's own keywords)
THESIS_METHODS: dict[str, tuple[str, dict[str, Any]]] = {
    "WF": ("wire_fitting", {}),
    "ADHDP": ("adhdp", {}),
    "ADHDP-delayed": ("adhdp", {"actor_update_probability": "delayed"}),
    "IA": ("interpolating_actors", {}),
    "IA-delayed": ("interpolating_actors", {"actor_update_probability": "delayed"}),
    "CAI": ("cai", {}),
    "CAI-var": ("cai", {"variance": True}),
}
BASELINES: dict[str, str] = {"DDPG": "ddpg", "TD3": "td3", "TQC": "tqc"}
EXPLORATIONS = ("gaussian", "epsilon_greedy")
MODES = ("thesis", "replay")


@dataclass(frozen=True)
class Task:
    """A task of the grid: its score's name and the level of the speed-of-learning table."""

    env_id: str
    unit: str
    level: float
    solved_at: float | None = None


TASKS: dict[str, Task] = {
    "ThesisTracking-v0": Task("ThesisTracking-v0", "mean reward per step", -1.0),
    "ThesisTrackingObstacle-v0": Task("ThesisTrackingObstacle-v0", "mean reward per step", -3.0),
    "ThesisCartPole-v0": Task("ThesisCartPole-v0", "steps balanced (of 1000)", 500.0, solved_at=1000.0),
    "Pendulum-v1": Task("Pendulum-v1", "return", -400.0),
    "MountainCarContinuous-v0": Task("MountainCarContinuous-v0", "return", 50.0),
}
THESIS_TASKS = ("ThesisTracking-v0", "ThesisTrackingObstacle-v0", "ThesisCartPole-v0")


@dataclass(frozen=True)
class Suite:
    """A named grid. ``steps`` None: each task's ``n_timesteps`` from the YAML files."""

    tasks: tuple[str, ...]
    methods: tuple[str, ...]
    explorations: tuple[str, ...]
    modes: tuple[str, ...]
    baselines: tuple[str, ...]
    seeds: int
    steps: int | None = None
    evaluations: int = 10
    eval_episodes: int = 10


SUITES: dict[str, Suite] = {
    "quick": Suite(
        THESIS_TASKS,
        tuple(THESIS_METHODS),
        ("gaussian",),
        ("thesis",),
        tuple(BASELINES),
        seeds=3,
        steps=10_000,
        evaluations=5,
        eval_episodes=5,
    ),
    "thesis": Suite(THESIS_TASKS, tuple(THESIS_METHODS), EXPLORATIONS, MODES, tuple(BASELINES), seeds=10),
    "full": Suite(tuple(TASKS), tuple(THESIS_METHODS), EXPLORATIONS, MODES, tuple(BASELINES), seeds=10),
}


class ConfigError(ValueError):
    """A bad suite, method, task or hyperparameter file, reported before any run starts."""


@dataclass(frozen=True)
class RunSpec:
    """One run of the grid: a method (with its exploration and mode) on a task with a seed."""

    method: str
    exploration: str | None
    mode: str | None
    task: str
    seed: int
    steps: int
    eval_every: int
    eval_episodes: int
    config_file: str
    hyperparams: dict[str, Any] = field(hash=False, compare=False)

    @property
    def label(self) -> str:
        """The method as the tables name it, e.g. ``CAI gaussian thesis`` or ``TD3``."""
        return " ".join(part for part in (self.method, self.exploration, self.mode) if part)

    @property
    def run_id(self) -> str:
        return f"{self.task}/{self.label.replace(' ', '__')}__seed{self.seed}"

    def fingerprint(self) -> str:
        """Changes when anything that shapes the run changes: a changed config is run again."""
        data = asdict(self)
        return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()[:16]


def config_path(method: str, mode: str | None) -> Path:
    if method in BASELINES:
        return HYPERPARAMS / "baselines" / f"{BASELINES[method]}.yml"
    return HYPERPARAMS / str(mode) / f"{THESIS_METHODS[method][0]}.yml"


def _shown(path: Path) -> str:
    """The file's path as errors and records show it: relative to the repository when inside it."""
    root = Path(__file__).resolve().parent.parent
    return str(path.resolve().relative_to(root)) if path.resolve().is_relative_to(root) else str(path)


def load_yaml(path: Path) -> dict[str, Any]:
    """A hyperparameter file as a dict of env id to entry, or a ConfigError naming the file."""
    import yaml

    if not path.exists():
        raise ConfigError(f"{_shown(path)}: no such hyperparameter file")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise ConfigError(f"{_shown(path)}: malformed YAML: {error}") from error
    if not isinstance(data, dict) or not all(isinstance(entry, dict) for entry in data.values()):
        raise ConfigError(f"{_shown(path)}: expected a mapping of env ids to mappings of hyperparameters")
    return data


def parse_policy_kwargs(text: str | dict[str, Any], where: str) -> dict[str, Any]:
    """rl-zoo3's ``"dict(net_arch=[64, 64], activation_fn=nn.Tanh)"``, parsed without eval."""
    if isinstance(text, dict):
        return dict(text)
    try:
        tree = ast.parse(str(text), mode="eval").body
        return _literal(tree)
    except (SyntaxError, ValueError) as error:
        message = f"{where}: policy_kwargs {text!r} is not a dict(...) of literals and nn.* names: {error}"
        raise ConfigError(message) from error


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


def select(names: list[str] | None, known: tuple[str, ...] | list[str], what: str) -> tuple[str, ...]:
    """The requested names, or a ConfigError that lists the known ones."""
    if names is None:
        return tuple(known)
    unknown = [name for name in names if name not in known]
    if unknown:
        raise ConfigError(f"unknown {what} {unknown}: expected some of {list(known)}")
    return tuple(names)


def build_grid(
    suite_name: str,
    seeds: int | None = None,
    methods: list[str] | None = None,
    tasks: list[str] | None = None,
    steps: int | None = None,
) -> list[RunSpec]:
    """Every run of a suite (optionally narrowed), with its hyperparameters read and checked."""
    if suite_name not in SUITES:
        raise ConfigError(f"unknown suite {suite_name!r}: expected one of {list(SUITES)}")
    suite = SUITES[suite_name]
    chosen_methods = select(methods, (*suite.methods, *suite.baselines), "method")
    chosen_tasks = select(tasks, suite.tasks, "task")
    if seeds is not None and seeds < 1:
        raise ConfigError(f"seeds={seeds}: expected at least 1")
    if steps is not None and steps < 1:
        raise ConfigError(f"steps={steps}: expected at least 1")
    specs = []
    for task in chosen_tasks:
        for method in chosen_methods:
            variants = (
                [(None, None)] if method in BASELINES else [(e, m) for m in suite.modes for e in suite.explorations]
            )
            for exploration, mode in variants:
                path = config_path(method, mode)
                entries = load_yaml(path)
                if task not in entries:
                    raise ConfigError(f"{_shown(path)}: no entry for task {task!r}")
                entry = entries[task]
                budget = steps or suite.steps or entry.get("n_timesteps")
                if not isinstance(budget, (int, float)) or budget < 1:
                    message = f"n_timesteps={budget!r}: expected a number of steps >= 1"
                    raise ConfigError(f"{_shown(path)}: {task}: {message}")
                budget = int(budget)
                for seed in range(seeds or suite.seeds):
                    specs.append(
                        RunSpec(
                            method=method,
                            exploration=exploration,
                            mode=mode,
                            task=task,
                            seed=seed,
                            steps=budget,
                            eval_every=max(budget // suite.evaluations, 1),
                            eval_episodes=suite.eval_episodes,
                            config_file=_shown(path),
                            hyperparams=dict(entry),
                        )
                    )
    return specs
