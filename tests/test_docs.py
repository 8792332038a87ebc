"""Every Python example in README.md and docs/ runs as written (with learn() cut to 200 steps)."""

import re
from pathlib import Path

import pytest

from benchmarks import generated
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
    pytest.param(module, arguments, block, id=f"{page.parent.name}/{page.name}: python -m {module}{arguments}")
    for page in generated.pages()
    for module, arguments, block in generated.blocks(page.read_text())
]


def test_the_readme_and_the_method_pages_have_generated_tables():
    ids = {table.id.split("/", 1)[1] for table in GENERATED}
    assert "README.md: python -m benchmarks.report benchmarks/results/thesis --section Headline" in ids
    assert "README.md: python -m benchmarks.comparison --section Headline" in ids  # the fair benchmark's
    assert "learning-targets.md: python -m experiments.targets --matrix" in ids
    pages = {i.split(":")[0] for i in ids}
    assert pages >= {"README.md", "cai.md", "adhdp.md", "wire_fitting.md", "benchmarks.md", "learning-targets.md"}


@pytest.mark.parametrize(("module", "arguments", "block"), GENERATED)
def test_a_generated_block_is_what_its_command_prints_now(module, arguments, block):
    """A block between ``<!-- generated: python -m MODULE ARGS -->`` and ``<!-- /generated -->`` holds what
    the command prints now, from the shipped files and the records on file: a file's entry, a run or a report
    changed without the page following goes red (``python -m benchmarks.generated`` fills them again)."""
    assert block == generated.output(module, arguments), f"python -m {module}{arguments}"
