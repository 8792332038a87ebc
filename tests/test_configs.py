"""The standard suite's configuration: rl-zoo3's published baselines, copied and checked against the installed
zoo, and one budget per task for every row."""

from pathlib import Path

import pytest
import yaml

from benchmarks import configs
from sb3_contcontrol.zoo.config import load_yaml


def zoo_file(algo):
    import rl_zoo3

    return yaml.safe_load((Path(rl_zoo3.__file__).parent / "hyperparams" / f"{algo}.yml").read_text())


@pytest.mark.parametrize("algo", ["td3", "sac", "tqc"])
def test_the_standard_baselines_are_rl_zoo3s_published_entries(algo):
    copies = load_yaml(configs.ZOO_BASELINES / f"{algo}.yml")
    published = zoo_file(algo)
    assert list(copies) == list(configs.STANDARD_TASKS)
    for task, entry in copies.items():
        source = configs.ZOO_SOURCES.get(task, task)
        assert entry == published[source], f"{algo}.yml: {task} differs from rl-zoo3's {source}"


def test_every_row_of_a_standard_task_has_the_tasks_budget_and_the_baselines_come_from_rl_zoo3():
    specs = configs.build_grid("standard", tasks=["Pendulum-v1", "Hopper-v5"])
    budgets = {(spec.task, spec.steps) for spec in specs}
    assert budgets == {("Pendulum-v1", 20_000), ("Hopper-v5", 100_000)}
    baselines = {spec.config_file for spec in specs if spec.method in configs.BASELINES}
    assert baselines == {f"benchmarks/hyperparams/rl-zoo3/{algo}.yml" for algo in ("td3", "sac", "tqc")}
    assert {spec.label for spec in specs if spec.task == "Hopper-v5"} >= {"SAC", "CAI gaussian replay"}
    assert all(spec.seed < 10 for spec in specs) and len(specs) == 2 * (7 + 3) * 10


def test_the_thesis_suite_keeps_its_rows_when_sac_joins_the_baselines():
    specs = configs.build_grid("thesis")
    assert len(specs) == 552 and not any(spec.method == "SAC" for spec in specs)
