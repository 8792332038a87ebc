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
