"""Models saved by an earlier version of the package, kept so that later versions are tested on loading them.

``tests/saved-models/`` holds one zip for each case of ``tests/test_save_load.py`` and ``actions.json``: the
versions that saved them, a fixed set of observations, and each model's greedy actions and state on them.
The files are written once per release that changes what a model saves, never to make a failing test pass:

    python -m tests.saved_models --write
"""

import json
import sys
from pathlib import Path

import numpy as np

FOLDER = Path(__file__).parent / "saved-models"


def case_name(algorithm: type, mode: str, index: int) -> str:
    return f"{index}-{algorithm.__name__}-{mode}"


def observations() -> np.ndarray:
    return np.random.default_rng(0).uniform(-1, 1, size=(20, 4)).astype(np.float32)


def state(model) -> dict:
    """What a loaded model must keep beside its networks."""
    return {
        "num_timesteps": model.num_timesteps,
        "exploration_rate": float(model.exploration_rate),
        "td_error_variance": float(getattr(model, "td_error_variance", 0.0)),
    }


def write() -> None:
    import gymnasium
    import stable_baselines3
    import torch as th

    import sb3_contcontrol
    from tests.test_save_load import CASES

    th.set_num_threads(1)
    FOLDER.mkdir(exist_ok=True)
    record = {
        "saved_by": {
            "sb3_contcontrol": sb3_contcontrol.__version__,
            "stable_baselines3": stable_baselines3.__version__,
            "torch": th.__version__,
            "gymnasium": gymnasium.__version__,
        },
        "observations": observations().tolist(),
        "models": {},
    }
    for index, (algorithm, mode, kwargs) in enumerate(CASES):
        settings = {**algorithm.presets[mode], **kwargs, "seed": 0}
        settings["policy_kwargs"] = {"net_arch": [16], **kwargs.get("policy_kwargs", {})}
        if mode == "replay":
            settings.update(buffer_size=500, batch_size=16, learning_starts=20)
        model = algorithm("MlpPolicy", "ThesisTracking-v0", **settings).learn(300)
        name = case_name(algorithm, mode, index)
        model.save(FOLDER / f"{name}.zip")
        actions = model.predict(observations(), deterministic=True)[0]
        record["models"][name] = {"actions": actions.tolist(), **state(model)}
    path = FOLDER / "actions.json"
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(record, indent=1) + "\n")
    tmp.replace(path)
    print(f"wrote {len(record['models'])} models to {FOLDER}")


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python -m tests.saved_models --write  (writes the saved-model fixtures anew)")
    write()
