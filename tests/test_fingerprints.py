"""Thesis mode learns the same numbers, bit for bit, whatever is done to make it faster.

A fingerprint is a hash of every parameter (and the learning state kept beside them) after a
fixed-seed run of 2,000 steps on the cart pole (survival reward: a reward on every step, and
episodes that end). They were recorded before any change to the hot path, for every variant,
both explorations, one and two envs, plus VecNormalize and the thesis-mode options that take
their own branch, and a few replay-mode runs (600 steps). A speed-up that changes a fingerprint
changes the method: it needs its own reason and a deliberate re-recording:

    python -m tests.test_fingerprints --write

The figures depend on torch's CPU kernels, which torch and its BLAS pick by processor: the
same code and torch build (the one constraints.txt pins) gave other figures on the AVX2 AMD EPYC
machine of 2026-12-19 than on the machine they were first recorded on. So each set is kept under
the machine it was recorded on (`machine()`: torch's CPU capability and the processor's model
name), and on a machine with no set the test is skipped, saying so. Record a new machine's set
only from a commit whose fingerprints pass on a recorded machine (``--write`` keeps the others).
"""

import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import VecNormalize

from sb3_contcontrol import ADHDP, CAI, DelayedActorUpdates, InterpolatingActors, WireFitting

FILE = Path(__file__).with_name("fingerprints.json")
STEPS = 2000

VARIANTS: dict[str, tuple[type, dict[str, Any]]] = {
    "wf": (WireFitting, {"learning_rate": 1e-3}),  # its preset's 0.01 runs away on this task (docs/wire_fitting.md)
    "adhdp": (ADHDP, {}),
    "adhdp-delayed": (ADHDP, {"actor_update_probability": DelayedActorUpdates()}),
    "ia": (InterpolatingActors, {"actor_rule": "normalized"}),  # eq. 3.7, recorded when it was the default
    "ia-delayed": (
        InterpolatingActors,
        {"actor_rule": "normalized", "actor_update_probability": DelayedActorUpdates()},
    ),
    "cai": (CAI, {}),
    "cai-var": (CAI, {"variance": True}),
}
# The branches of thesis mode that the grid of variants x explorations x envs does not reach.
EXTRAS: dict[str, tuple[str, dict[str, Any], bool]] = {
    "cai/vecnormalize": ("cai", {}, True),
    "adhdp/linear-actor": ("adhdp", {"policy_kwargs": {"net_arch": [64], "actor_output": "linear"}}, False),
    "adhdp/linear-actor-raw-center": (
        "adhdp",
        {"policy_kwargs": {"net_arch": [64], "actor_output": "linear"}, "exploration_center": "raw"},
        False,
    ),
    "adhdp/linear-actor-clipped-gradient": (
        "adhdp",
        {"policy_kwargs": {"net_arch": [64], "actor_output": "linear"}, "actor_gradient": "clipped"},
        False,
    ),
    "adhdp/linear-actor-straight-through": (
        "adhdp",
        {"policy_kwargs": {"net_arch": [64], "actor_output": "linear"}, "actor_gradient": "straight_through"},
        False,
    ),
    "ia/square-5-points": (
        "ia",
        {"policy_kwargs": {"net_arch": [64], "weight_function": "square", "interpolation_points": 5}},
        False,
    ),
    "ia/square-gradient-rule": (
        "ia",
        {"policy_kwargs": {"net_arch": [64], "weight_function": "square"}, "actor_rule": "gradient"},
        False,
    ),
    # reward_scale 0.1: unscaled, this critic's δ turns NaN at step 578 (now a DivergenceError)
    "cai/relu-two-layers": (
        "cai",
        {"policy_kwargs": {"net_arch": [32, 32], "activation_fn": th.nn.ReLU}, "reward_scale": 0.1},
        False,
    ),
    "wf/target-advantage": ("wf", {"online_target_tau": 0.01, "advantage_scaling": 0.5}, False),
    "wf/separate-networks-relative-smoothing": (
        "wf",
        {"policy_kwargs": {"net_arch": [64], "share_network": False, "relative_smoothing": True, "smoothing": 0.1}},
        False,
    ),
    "ia/gradient-rule": ("ia", {"actor_rule": "gradient", "reward_scale": 10.0}, False),
}


# Replay mode's few: its own speed-ups (the actor step's graph without the critic's parameters,
# Adam's foreach implementation, the training-mode flags) must not change its numbers either.
# One-step targets, as they were recorded (ADHDP's and IA's plain constructors take 3 in replay mode now).
REPLAY = {"online": False, "learning_starts": 100, "batch_size": 32, "tau": 0.005, "learning_rate": 1e-3, "n_steps": 1}
REPLAY_CASES: dict[str, tuple[str, dict[str, Any], bool]] = {
    "replay/wf": ("wf", REPLAY, False),
    # ADHDP's replay cases were recorded with tanh hidden units, replay mode's default then (ReLU now).
    "replay/adhdp": ("adhdp", {**REPLAY, "policy_kwargs": {"net_arch": [64], "activation_fn": th.nn.Tanh}}, False),
    "replay/ia": ("ia", REPLAY, False),
    "replay/ia-gradient-rule": ("ia", {**REPLAY, "actor_rule": "gradient"}, False),
    "replay/cai-var": ("cai-var", REPLAY, False),
    "replay/adhdp-relu-two-layers": (
        "adhdp",
        {**REPLAY, "policy_kwargs": {"net_arch": [32, 32], "activation_fn": th.nn.ReLU}},
        False,
    ),
    "replay/adhdp-linear-actor-clipped-gradient": (
        "adhdp",
        {
            **REPLAY,
            "policy_kwargs": {"net_arch": [64], "actor_output": "linear", "activation_fn": th.nn.Tanh},
            "actor_gradient": "clipped",
        },
        False,
    ),
    "replay/adhdp-linear-actor-straight-through": (
        "adhdp",
        {
            **REPLAY,
            "policy_kwargs": {"net_arch": [64], "actor_output": "linear", "activation_fn": th.nn.Tanh},
            "actor_gradient": "straight_through",
        },
        False,
    ),
    "replay/ia-square-5-points": (
        "ia",
        {**REPLAY, "policy_kwargs": {"net_arch": [64], "weight_function": "square", "interpolation_points": 5}},
        False,
    ),
}


def cases() -> dict[str, tuple[str, dict[str, Any], int, bool]]:
    grid = {
        f"{variant}/{exploration}/{n_envs}env": (variant, {"exploration": exploration}, n_envs, False)
        for variant in VARIANTS
        for exploration in ("gaussian", "epsilon_greedy")
        for n_envs in (1, 2)
    }
    extras = {**EXTRAS, **REPLAY_CASES}
    return {**grid, **{name: (variant, kwargs, 1, normalize) for name, (variant, kwargs, normalize) in extras.items()}}


def fingerprint(variant: str, kwargs: dict[str, Any], n_envs: int, normalize: bool) -> str:
    algorithm, variant_kwargs = VARIANTS[variant]
    env = make_vec_env("ThesisCartPole-v0", n_envs=n_envs, seed=0, env_kwargs={"reward_mode": "survival"})
    if normalize:
        env = VecNormalize(env)
    settings = {**algorithm.presets["thesis"], "policy_kwargs": {"net_arch": [64]}, **variant_kwargs, **kwargs}
    model = algorithm("MlpPolicy", env, seed=0, **settings)
    model.learn(STEPS if settings["online"] else 600)
    digest = hashlib.sha256()
    for name, tensor in model.policy.state_dict().items():
        digest.update(name.encode())
        digest.update(tensor.detach().cpu().numpy().tobytes())
    state = [model.num_timesteps, model._n_updates, model._episode_num, getattr(model, "td_error_variance", None)]
    digest.update(repr(state).encode())
    if normalize:
        digest.update(env.obs_rms.mean.tobytes() + env.ret_rms.var.tobytes())
    return digest.hexdigest()[:20]


def machine() -> str:
    """The key of this machine's set: torch's CPU capability and the processor's model name."""
    model = "unknown processor"
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.exists():
        for line in cpuinfo.read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    return f"{th.backends.cpu.get_cpu_capability()}, {model}"


@pytest.mark.parametrize("name", list(cases()))
def test_thesis_mode_learns_the_recorded_numbers(name):
    sets = json.loads(FILE.read_text())["machines"]
    if machine() not in sets:
        pytest.skip(f"no fingerprints recorded for this machine ({machine()}); recorded: {', '.join(sets)}")
    recorded = sets[machine()]
    assert name in recorded, f"no fingerprint recorded for {name}: python -m tests.test_fingerprints --write"
    assert fingerprint(*cases()[name]) == recorded[name]


if __name__ == "__main__":
    if sys.argv[1:] != ["--write"]:
        sys.exit("usage: python -m tests.test_fingerprints --write  (re-records this machine's fingerprints)")
    th.set_num_threads(1)
    sets = json.loads(FILE.read_text())["machines"] if FILE.exists() else {}
    sets[machine()] = {name: fingerprint(*case) for name, case in cases().items()}
    tmp = FILE.with_suffix(".tmp")
    tmp.write_text(json.dumps({"machines": sets}, indent=1) + "\n")
    tmp.replace(FILE)
    print(f"wrote {FILE}: {machine()}")
