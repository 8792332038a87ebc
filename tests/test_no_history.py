"""The product speaks of the software, not of how it was made: no development sessions, times of day,
commit hashes as dates or narrative of the machine in the user docs, docstrings, comments and the shipped
YAML files. The record of what was tried, and when, is experiments/."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PRODUCT = [
    ROOT / "README.md",
    *sorted((ROOT / "docs").glob("*.md")),
    *sorted((ROOT / "sb3_contcontrol").rglob("*.py")),
    *sorted((ROOT / "sb3_contcontrol").rglob("*.yml")),
    *sorted((ROOT / "envs").glob("*.py")),
    *sorted((ROOT / "benchmarks").glob("*.py")),
]
HISTORY = [
    r"\bsessions?\s+\d+",  # "since session 30"
    r"\b(?:this|that|a later|an earlier|the next) session\b",
    r"\b\d{1,2}:\d{2}(?::\d{2})?\s*UTC\b",  # "at 19:20 UTC"
    r"\bat [0-9a-f]{7,40}\b",  # a commit hash as a date: "at bcfe547"
    r"\b(?:slowed|slower|faster) (?:through|by) the (?:evening|morning|afternoon|day|hour)\b",
    r"\b(?:this|that|the) (?:evening|morning|afternoon)\b",
    r"\bthe machine (?:slowed|was slower|ran \S+ times slower)\b",
    r"\b(?:today|yesterday|tonight)\b",
]


def history_lines(text: str) -> list[str]:
    return [line.strip() for line in text.splitlines() if any(re.search(p, line, re.I) for p in HISTORY)]


@pytest.mark.parametrize("sentence", ["Since session 30 the entry is wider.", "It took 12 min at 19:20 UTC.",
                                      "Measured at bcfe547.", "The machine slowed through the evening.",
                                      "Measured today, alone."])  # fmt: skip
def test_the_check_catches_a_history_sentence(sentence):
    assert history_lines(sentence)


def test_the_check_passes_plain_product_text():
    assert not history_lines("The actor moves toward a only when δ > 0 (eq. 3.9); seeds 0-9 are the evaluation seeds.")


@pytest.mark.parametrize("path", PRODUCT, ids=lambda path: path.relative_to(ROOT).as_posix())
def test_no_development_history_in_the_product(path):
    assert history_lines(path.read_text()) == []
