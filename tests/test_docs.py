"""Every Python example in README.md and docs/ runs as written (with learn() cut to 200 steps)."""

import re
from pathlib import Path

import pytest

from sb3_contcontrol.common.off_policy import ThesisOffPolicyAlgorithm

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
EXAMPLES = [
    pytest.param(block, id=f"{page.name}-{number}")
    for page in PAGES
    for number, block in enumerate(re.findall(r"```python\n(.*?)```", page.read_text(), flags=re.S))
]


def test_every_page_has_its_examples_collected():
    pages = {example.id.split("-")[0] for example in EXAMPLES}
    assert {"README.md", "cai.md", "adhdp.md", "wire_fitting.md", "interpolating_actors.md"} <= pages


@pytest.mark.parametrize("block", EXAMPLES)
def test_the_example_runs(block, tmp_path, monkeypatch):
    learn = ThesisOffPolicyAlgorithm.learn

    def short_learn(self, total_timesteps=200, *args, **kwargs):
        return learn(self, min(total_timesteps, 200), *args, **kwargs)

    monkeypatch.setattr(ThesisOffPolicyAlgorithm, "learn", short_learn)
    monkeypatch.chdir(tmp_path)
    exec(compile(block, "<example>", "exec"), {"__name__": "__example__"})


GENERATED = [
    pytest.param(page, arguments, block, id=f"{page.name}-{arguments or 'all'}")
    for page in PAGES
    for arguments, block in re.findall(
        r"<!-- python -m experiments\.targets ?(.*?) -->\n(.*?)<!-- /", page.read_text(), flags=re.S
    )
]


def test_the_readme_has_its_generated_tables():
    assert {"README.md---matrix", "README.md---value-scales"} <= {table.id for table in GENERATED}


@pytest.mark.parametrize(("page", "arguments", "block"), GENERATED)
def test_a_generated_table_is_what_its_command_prints_now(page, arguments, block, capsys):
    """A table between ``<!-- python -m experiments.targets ARGS -->`` and the next ``<!-- /... -->`` has the rows
    the command prints now, from the shipped files and the runs on file: a file's entry or a run changed without
    the page following goes red. (The lines that are not table rows are the page's own words.)"""
    from experiments import targets

    targets.main(arguments.split())

    def rows(text: str) -> list[str]:
        return [line for line in text.splitlines() if line.startswith("|")]

    assert rows(block) == rows(capsys.readouterr().out), f"{page.name}: python -m experiments.targets {arguments}"
