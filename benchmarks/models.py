"""The model of one run, built from its spec as ``python -m sb3_contcontrol.zoo train`` builds it, and the
callback that stops a run whose actions diverge. The harness and the compute axis build their models here."""

from collections.abc import Iterable
from typing import Any

import numpy as np

from benchmarks.configs import RunSpec, zoo_algo


def make_model(spec: RunSpec, tensorboard_log: str | None = None, seed: int | None = None) -> Any:
    """The model of one run: its entry (as read from its file, ``spec.config``, when the grid was built) and
    the grid's exploration, turned into a model by rl-zoo3's own code, as ``python -m
    sb3_contcontrol.zoo train`` does it (:func:`sb3_contcontrol.zoo.build_model`). The zoo's
    ``normalize`` (VecNormalize) works: evaluation normalises observations with the run's frozen
    statistics and scores the raw task."""
    from sb3_contcontrol.zoo import build_model

    model, _ = build_model(
        zoo_algo(spec.method),
        spec.task,
        spec.config,
        seed=spec.seed if seed is None else seed,
        hyperparams=spec.overrides(),
        n_timesteps=spec.steps,
        tensorboard_log=tensorboard_log,
    )
    return model


def validate(specs: Iterable[RunSpec]) -> None:
    """Build each distinct configuration once, so a bad file fails before any run starts."""
    seen = set()
    for spec in specs:
        key = (spec.label, spec.task)
        if key not in seen:
            seen.add(key)
            make_model(spec, seed=0).env.close()


def divergence_check() -> Any:
    """A callback that stops a run whose actions turn NaN or infinite (SB3 would go on silently)."""
    from stable_baselines3.common.callbacks import BaseCallback

    class DivergenceCheck(BaseCallback):
        def _on_step(self) -> bool:
            actions = self.locals.get("actions")
            if actions is not None and not np.all(np.isfinite(actions)):
                raise FloatingPointError(f"non-finite action at step {self.num_timesteps}")
            return True

    return DivergenceCheck()
