"""The benchmark grid's vocabulary: methods, tasks, suites, and the hyperparameter files.

Hyperparameters are the package's shipped files (``sb3_contcontrol/hyperparams/``), in
rl-zoo3's format, the same files ``python -m sb3_contcontrol.zoo train`` reads: one file per
algorithm name (``thesis/cai-var.yml``, ``replay/adhdp-delayed.yml``, ``baselines/td3.yml``, ...),
one top-level key per env id. Each method of the grid is one of those names; the exploration
is the grid's (passed to the model as an override, like the zoo's ``-params``).
"""

import ast
import functools
import hashlib
import inspect
import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from sb3_contcontrol.zoo.config import HYPERPARAMS, ConfigError, load_yaml, shown

# The grid's names of the methods: each is an rl-zoo3 algorithm name with a shipped file of its own.
THESIS_METHODS: dict[str, str] = {
    "WF": "wf",
    "ADHDP": "adhdp",
    "ADHDP-delayed": "adhdp-delayed",
    "IA": "ia",
    "IA-delayed": "ia-delayed",
    "CAI": "cai",
    "CAI-var": "cai-var",
}
BASELINES: dict[str, str] = {"DDPG": "ddpg", "TD3": "td3", "TQC": "tqc", "SAC": "sac"}
THESIS_BASELINES = ("DDPG", "TD3", "TQC")  # the thesis suites' (SAC is the standard suite's)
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
    "LunarLanderContinuous-v3": Task("LunarLanderContinuous-v3", "return", 200.0),
    "InvertedPendulum-v5": Task("InvertedPendulum-v5", "return", 900.0),
    "InvertedDoublePendulum-v5": Task("InvertedDoublePendulum-v5", "return", 9000.0),
    "Hopper-v5": Task("Hopper-v5", "return", 1000.0),
    "HalfCheetah-v5": Task("HalfCheetah-v5", "return", 1500.0),
}
THESIS_TASKS = ("ThesisTracking-v0", "ThesisTrackingObstacle-v0", "ThesisCartPole-v0")
# Gymnasium's continuous-control tasks; LunarLander needs Box2D and the last four MuJoCo (the ``standard`` extra).
STANDARD_TASKS = (
    "Pendulum-v1",
    "MountainCarContinuous-v0",
    "LunarLanderContinuous-v3",
    "InvertedPendulum-v5",
    "InvertedDoublePendulum-v5",
    "Hopper-v5",
    "HalfCheetah-v5",
)
# rl-zoo3's published TD3, SAC and TQC entries (benchmarks/hyperparams/rl-zoo3/), and the zoo's entry each of
# its tasks copies where the zoo has none of that name.
ZOO_BASELINES = Path(__file__).parent / "hyperparams" / "rl-zoo3"
ZOO_SOURCES = {
    "InvertedPendulum-v5": "default",
    "InvertedDoublePendulum-v5": "default",
    "Hopper-v5": "Hopper-v4",
    "HalfCheetah-v5": "HalfCheetah-v4",
}


@dataclass(frozen=True)
class Suite:
    """A named grid. ``steps`` None: each task's ``n_timesteps`` from the YAML files.

    ``seeds`` is every row's number of seeds unless ``replay_seeds`` (the thesis's methods in
    replay mode, with ``replay_explorations``, default ``explorations``) or ``baseline_seeds``
    (per baseline) say otherwise: the costly rows can have fewer seeds than the thesis-mode ones.
    ``task_steps`` gives a task a budget of its own (every row the same), ahead of ``steps``;
    ``baseline_folder`` is where the baselines' files are (None: the package's ``baselines/``).
    """

    tasks: tuple[str, ...]
    methods: tuple[str, ...]
    explorations: tuple[str, ...]
    modes: tuple[str, ...]
    baselines: tuple[str, ...]
    seeds: int
    steps: int | None = None
    evaluations: int = 10
    eval_episodes: int = 10
    replay_seeds: int | None = None
    replay_explorations: tuple[str, ...] | None = None
    baseline_seeds: tuple[tuple[str, int], ...] = ()
    task_steps: tuple[tuple[str, int], ...] = ()
    baseline_folder: Path | None = None

    def seeds_of(self, method: str, mode: str | None) -> int:
        """The number of seeds of a row: a baseline, or a thesis method in a mode."""
        if method in BASELINES:
            return dict(self.baseline_seeds).get(method, self.seeds)
        return (self.replay_seeds or self.seeds) if mode == "replay" else self.seeds

    def variants(self, method: str) -> list[tuple[str | None, str | None]]:
        """The (exploration, mode) rows of a method: one for a baseline."""
        if method in BASELINES:
            return [(None, None)]
        rows = []
        for mode in self.modes:
            explorations = (self.replay_explorations or self.explorations) if mode == "replay" else self.explorations
            rows += [(exploration, mode) for exploration in explorations]
        return rows


SUITES: dict[str, Suite] = {
    "quick": Suite(
        THESIS_TASKS,
        tuple(THESIS_METHODS),
        ("gaussian",),
        ("thesis",),
        ("DDPG", "TD3"),  # not TQC: 46% of the 90 runs' training CPU-seconds with it; thesis and full keep it
        seeds=3,
        steps=10_000,
        evaluations=5,
        eval_episodes=5,
    ),
    # The thesis's comparison (issue 13): both explorations in thesis mode and DDPG and TD3, 10 seeds;
    # the costly rows (replay mode with Gaussian exploration, TQC) 3 seeds.
    "thesis": Suite(
        THESIS_TASKS,
        tuple(THESIS_METHODS),
        EXPLORATIONS,
        MODES,
        THESIS_BASELINES,
        seeds=10,
        replay_seeds=3,
        replay_explorations=("gaussian",),
        baseline_seeds=(("TQC", 3),),
    ),
    "full": Suite(
        (*THESIS_TASKS, "Pendulum-v1", "MountainCarContinuous-v0"),
        tuple(THESIS_METHODS),
        EXPLORATIONS,
        MODES,
        THESIS_BASELINES,
        seeds=10,
    ),
    # The standard tasks (issue 46): the seven variants in replay mode beside TD3, SAC and TQC with rl-zoo3's
    # published entries, every row at the task's budget here: the zoo's 20,000 steps on Pendulum, else
    # 100,000 (the zoo's are 50,000 to 1,000,000; experiments/standard-tasks.md gives the cost).
    "standard": Suite(
        STANDARD_TASKS,
        tuple(THESIS_METHODS),
        ("gaussian",),
        ("replay",),
        ("TD3", "SAC", "TQC"),
        seeds=10,
        task_steps=tuple((task, 20_000 if task == "Pendulum-v1" else 100_000) for task in STANDARD_TASKS),
        baseline_folder=ZOO_BASELINES,
    ),
}


# The evaluation episodes: tuning (Optuna's trials, the grids, validation) and the older suites score on
# the episodes seeded 10,000 and up; the protocols' reports score on those seeded 20,000 and up, which
# no tuning has seen (benchmarks.protocols).
TUNING_EPISODES = 10_000
HELD_OUT_EPISODES = 20_000
# The protocols evaluate each chosen row on these training seeds (the grids and studies tune on 100 and up).
EVALUATION_SEEDS = tuple(range(10))
_PROTOCOL_DEFAULTS: dict[str, Any] = {"eval_seed": TUNING_EPISODES, "final_episodes": None, "point": None}


@dataclass(frozen=True)
class RunSpec:
    """One run of the grid: a method (with its exploration and mode) on a task with a seed.

    It is scored greedily on ``eval_episodes`` episodes seeded from ``eval_seed`` every ``eval_every``
    steps, and at the end on ``final_episodes`` (None: ``eval_episodes``). ``point`` names a point of a
    protocol's grid (``benchmarks.protocols``), None for a suite's run; ``config_file`` is the file the
    entry was read from.
    """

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
    eval_seed: int = TUNING_EPISODES
    final_episodes: int | None = None
    point: str | None = None

    @property
    def label(self) -> str:
        """The method as the tables name it, e.g. ``CAI gaussian thesis`` or ``TD3``."""
        return " ".join(part for part in (self.method, self.exploration, self.mode) if part)

    @property
    def run_id(self) -> str:
        point = f"__{self.point}" if self.point else ""
        return f"{self.task}/{self.label.replace(' ', '__')}{point}__seed{self.seed}"

    @property
    def config(self) -> Path:
        """The hyperparameter file the run's model is built from (its entry is ``hyperparams``)."""
        path = Path(self.config_file)
        if path.is_absolute():
            return path
        return next((root / path for root in (HYPERPARAMS.parent.parent, Path.cwd()) if (root / path).exists()), path)

    def overrides(self) -> dict[str, Any]:
        """What the run gives its constructor beyond the defaults: its entry, and for a thesis method
        the grid's exploration. :func:`benchmarks.models.make_model` builds the model from it, and the
        fingerprint leaves out the defaults it sets (:func:`reaching_defaults`)."""
        if self.method in BASELINES:
            return dict(self.hyperparams)
        return {**self.hyperparams, "exploration": self.exploration}

    def fingerprint(self) -> str:
        """Changes when anything that shapes the run changes: a changed config is run again, and so is a
        run whose method's constructor defaults changed (:func:`changed_defaults`)."""
        data = asdict(self)
        for name, default in _PROTOCOL_DEFAULTS.items():  # runs made before these fields keep their fingerprints
            if data[name] == default:
                del data[name]
        changed = reaching_defaults(self.method, self.overrides())
        if changed:
            data["changed_defaults"] = changed
        return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()[:16]


# The constructor defaults of every method when fingerprints began to cover them (2026-12-19).
# A fingerprint adds only the defaults that differ from these, so the runs saved before keep theirs, and a
# later change of a default (in this package, or in an upgraded SB3) makes the runs it shapes stale.
# Never edit the file: the runs made since a change would then be stale again, for nothing.
FROZEN_DEFAULTS = Path(__file__).with_name("frozen-defaults.json")


def constructor_defaults(method: str) -> dict[str, str]:
    """What shapes a run of ``method`` beyond its file's entry, each as its repr: the keyword defaults of its
    algorithm's constructors (its class's and its bases', the nearest first), ``algorithm.<name>``; those of
    its ``MlpPolicy``, ``policy.<name>``; and the class's replay-mode units, ``replay_activation_fn``. Defaults
    a constructor sets in its body are not here (the fingerprint tests, tests/test_fingerprints.py, see those)."""
    from rl_zoo3.utils import ALGOS

    from sb3_contcontrol.zoo import ALGORITHMS

    algorithm = ALGORITHMS.get(zoo_algo(method)) or ALGOS[zoo_algo(method)]
    found = {f"algorithm.{name}": value for name, value in _signature_defaults(algorithm).items()}
    policy = algorithm.policy_aliases["MlpPolicy"]
    found |= {f"policy.{name}": value for name, value in _signature_defaults(policy).items()}
    if hasattr(algorithm, "replay_activation_fn"):
        found["replay_activation_fn"] = repr(algorithm.replay_activation_fn)
    return found


def _signature_defaults(cls: type) -> dict[str, str]:
    defaults: dict[str, str] = {}
    for klass in cls.__mro__:
        init = klass.__dict__.get("__init__")
        if init is None:
            continue
        for name, parameter in inspect.signature(init).parameters.items():
            if parameter.default is not inspect.Parameter.empty:
                defaults.setdefault(name, repr(parameter.default))
    return defaults


def frozen_defaults(method: str) -> dict[str, str]:
    """The constructor defaults of ``method`` as they were frozen (``FROZEN_DEFAULTS``)."""
    return json.loads(FROZEN_DEFAULTS.read_text()).get(method, {})


# Keywords added to a constructor after the freeze whose default keeps the earlier behaviour, number for
# number: such a default shapes no run, so it leaves the fingerprints as they were. Each entry names its
# evidence; a different default of the same keyword still counts as changed.
INERT_NEW_DEFAULTS: dict[str, dict[str, str]] = {
    # None: no clip (tests/test_fingerprints.py passed unchanged; two as-ran grid runs made again gave the same
    # final scores, bit for bit)
    "WF": {"algorithm.td_error_clip": "None"},
}


@functools.cache
def changed_defaults(method: str) -> dict[str, str]:
    """The constructor defaults of ``method`` that differ from the frozen ones (``FROZEN_DEFAULTS``), but for a
    keyword added since with the default ``INERT_NEW_DEFAULTS`` lists."""
    frozen = frozen_defaults(method)
    inert = INERT_NEW_DEFAULTS.get(method, {})
    return {
        name: value
        for name, value in constructor_defaults(method).items()
        if frozen.get(name) != value and not (name not in frozen and inert.get(name) == value)
    }


def reaching_defaults(method: str, overrides: dict[str, Any]) -> dict[str, str]:
    """The changed defaults of ``method`` (:func:`changed_defaults`) that reach a run given ``overrides``.
    Two kinds do not, so a changed default leaves those runs' fingerprints as they were: a constructor
    default the run sets itself (``algorithm.<name>`` with ``name`` in ``overrides``; a policy default
    always counts, ``policy_kwargs`` being code), and an ``n_steps`` default that comes to the same
    value in the run's mode as the frozen one (:func:`~sb3_contcontrol.common.off_policy.plain_n_steps`:
    None is 1 in thesis mode, as 1 is)."""
    from sb3_contcontrol.common.off_policy import plain_n_steps

    changed = changed_defaults(method)
    if not changed:
        return changed
    frozen = frozen_defaults(method)
    reaching = {}
    for name, value in changed.items():
        if name.startswith("algorithm.") and name.removeprefix("algorithm.") in overrides:
            continue
        if name == "algorithm.n_steps" and name in frozen:
            default_online = constructor_defaults(method).get("algorithm.online", "False")  # baselines: none
            online = overrides.get("online", ast.literal_eval(default_online))
            before, now = (plain_n_steps(ast.literal_eval(v), bool(online)) for v in (frozen[name], value))
            if before == now:
                continue
        reaching[name] = value
    return reaching


# The as-ran protocol's grids (benchmarks.protocols), by kind of row: every row has GRID_SIZE points,
# the product of its axes.
GRIDS: dict[str, dict[str, list[float]]] = {
    "actor and critic": {  # ADHDP, IA and CAI, plain and delayed or with the variance
        "learning_rate": [0.01, 0.1],
        "actor_learning_rate": [0.001, 0.01],
        "reward_scale": [0.1, 1.0],
    },
    "one network": {"learning_rate": [0.003, 0.01, 0.03, 0.1], "reward_scale": [0.1, 1.0]},  # Wire Fitting
    "baseline": {"learning_rate": [1e-4, 3e-4, 1e-3, 3e-3], "tau": [0.005, 0.02]},  # DDPG, TD3
}
GRID_SIZE = 8


def grid_kind(method: str) -> str:
    """Which of ``GRIDS`` a method's rows search."""
    if method in BASELINES:
        return "baseline"
    return "one network" if method == "WF" else "actor and critic"


def zoo_algo(method: str) -> str:
    """The rl-zoo3 algorithm name of a method of the grid."""
    return BASELINES.get(method) or THESIS_METHODS[method]


def config_path(method: str, mode: str | None, baseline_folder: Path | None = None) -> Path:
    """A method's file: the thesis's methods' of ``mode``; a baseline's in ``baseline_folder`` (None: the
    package's ``baselines/``)."""
    if method in BASELINES:
        return (baseline_folder or HYPERPARAMS / "baselines") / f"{BASELINES[method]}.yml"
    return HYPERPARAMS / str(mode) / f"{THESIS_METHODS[method]}.yml"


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
    modes: list[str] | None = None,
) -> list[RunSpec]:
    """Every run of a suite (optionally narrowed), with its hyperparameters read and checked.

    ``seeds`` (when given) is every row's number of seeds, overriding the suite's per-row counts.
    ``modes`` narrows the thesis methods' rows to those modes; the baselines, which have none, stay
    (``methods`` narrows them).
    """
    if suite_name not in SUITES:
        raise ConfigError(f"unknown suite {suite_name!r}: expected one of {list(SUITES)}")
    suite = SUITES[suite_name]
    chosen_methods = select(methods, (*suite.methods, *suite.baselines), "method")
    chosen_tasks = select(tasks, suite.tasks, "task")
    chosen_modes = select(modes, suite.modes, "mode")
    if seeds is not None and seeds < 1:
        raise ConfigError(f"seeds={seeds}: expected at least 1")
    if steps is not None and steps < 1:
        raise ConfigError(f"steps={steps}: expected at least 1")
    specs = []
    for task in chosen_tasks:
        for method in chosen_methods:
            for exploration, mode in suite.variants(method):
                if mode is not None and mode not in chosen_modes:
                    continue
                path = config_path(method, mode, suite.baseline_folder)
                entries = load_yaml(path)
                if task not in entries:
                    raise ConfigError(f"{shown(path)}: no entry for task {task!r}")
                entry = entries[task]
                budget = steps or dict(suite.task_steps).get(task) or suite.steps or entry.get("n_timesteps")
                if not isinstance(budget, (int, float)) or budget < 1:
                    message = f"n_timesteps={budget!r}: expected a number of steps >= 1"
                    raise ConfigError(f"{shown(path)}: {task}: {message}")
                budget = int(budget)
                for seed in range(seeds or suite.seeds_of(method, mode)):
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
                            config_file=shown(path),
                            hyperparams=dict(entry),
                        )
                    )
    return specs
