"""The throughput table: a ratio is the median of the per-round ratios to the baseline, not a ratio of medians."""

from benchmarks import speed


def test_the_table_gives_the_median_of_the_per_round_ratios():
    record = {
        "env": "ThesisCartPole-v0", "mode": "thesis", "net": [64], "steps": 10, "rounds": 3, "baseline": "DDPG",
        "date": "2026-01-01", "commit": "abc1234", "speed_probe": [0.05, 0.04],
        "steps_per_second": {"DDPG": [100.0, 200.0, 300.0], "CAI": [300.0, 400.0, 900.0]},
    }  # fmt: skip
    text = speed.table(record)
    assert "| DDPG | 200 | 1.00 |" in text
    assert "| CAI | 400 | 3.00 |" in text  # rounds 3, 2, 3: median 3 (the ratio of the medians would be 2)
    assert "measured 2026-01-01 (commit abc1234, speed_probe 0.040 s)" in text
