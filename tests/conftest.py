import pytest
import torch as th

from tests.helpers import Clock

# Two cores; the tests' networks are tiny: one thread is faster and keeps runs reproducible.
th.set_num_threads(1)


@pytest.fixture
def fake_models(monkeypatch):
    """Replaces the harness's model builder by fake models, keyed by label, on a fake clock."""
    from benchmarks import compute, scoring

    clock = Clock()
    models = {}
    monkeypatch.setattr(compute, "_clock", clock)
    monkeypatch.setattr(scoring, "speed_probe", lambda: 0.5)
    monkeypatch.setattr(compute, "make_model", lambda spec, seed=None: models[spec.label])
    return clock, models
