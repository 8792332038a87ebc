"""Figure: a trained Wire Fitting Q(s, ·) for one state of the cart pole (a 1-D action).

    python -m experiments.wire_figure --steps 30000 --out docs/wire_fitting_q.png

Trains Wire Fitting in thesis mode on ThesisCartPole-v0 (survival reward, see docs/wire_fitting.md), then
draws, for one start state, each wire (a_i(s), q_i(s)) and the interpolation Q(s, a) over a
dense grid of actions. The greedy action, the best wire's, is marked. The PNG is written
atomically (to a temporary file, then renamed).
"""

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch as th

from benchmarks.atomic import save_figure
from sb3_contcontrol import WireFitting


def train(steps: int, seed: int, n_wires: int, learning_rate: float) -> WireFitting:
    env = gym.make("ThesisCartPole-v0", reward_mode="survival")
    model = WireFitting(
        "MlpPolicy",
        env,
        **{**WireFitting.presets["thesis"], "learning_rate": learning_rate},
        gamma=0.99,
        exploration_std=0.3,
        policy_kwargs={"net_arch": [64], "n_wires": n_wires},
        seed=seed,
    )
    return model.learn(steps)


def wires_and_curve(model: WireFitting, observation: np.ndarray, points: int = 801) -> dict[str, np.ndarray]:
    """The wires of one state and the interpolation over a grid of (scaled) actions."""
    obs = th.as_tensor(observation, dtype=th.float32).view(1, -1)
    grid = th.linspace(-1, 1, points).view(-1, 1)
    with th.no_grad():
        wire_actions, wire_values = model.q_net(obs)
        curve = model.q_net.interpolate(wire_actions.expand(points, -1, -1), wire_values.expand(points, -1), grid)
    return {
        "wire_actions": wire_actions[0, :, 0].numpy(),
        "wire_values": wire_values[0].numpy(),
        "grid": grid[:, 0].numpy(),
        "curve": curve[:, 0].numpy(),
    }


def draw(data: dict[str, np.ndarray], out: Path, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0), dpi=120)
    ax.plot(data["grid"], data["curve"], color="tab:blue", label="interpolated Q(s, a)")
    ax.scatter(data["wire_actions"], data["wire_values"], color="tab:red", zorder=3, label="wires (a_i(s), q_i(s))")
    best = int(np.argmax(data["wire_values"]))
    ax.scatter(
        data["wire_actions"][best],
        data["wire_values"][best],
        s=160,
        facecolors="none",
        edgecolors="black",
        zorder=4,
        label="greedy action (best wire)",
    )
    ax.set_xlabel("action a (scaled to [-1, 1])")
    ax.set_ylabel("value")
    ax.set_title(title)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    save_figure(fig, out)
    plt.close(fig)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--steps", type=int, default=30_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--n-wires", type=int, default=9)
    parser.add_argument(
        "--learning-rate", type=float, default=1e-4, help="thesis mode's 0.01 diverges here within 2,000 steps"
    )
    parser.add_argument("--out", type=Path, default=Path("docs/wire_fitting_q.png"))
    args = parser.parse_args()
    th.set_num_threads(1)

    model = train(args.steps, args.seed, args.n_wires, args.learning_rate)
    observation, _ = gym.make("ThesisCartPole-v0").reset(seed=12345)
    data = wires_and_curve(model, observation)
    state = ", ".join(f"{x:.2f}" for x in observation)
    draw(data, args.out, f"Wire Fitting after {args.steps} steps, cart pole state ({state})")
    best = int(np.argmax(data["wire_values"]))
    wire = f"a = {data['wire_actions'][best]:.3f}, q = {data['wire_values'][best]:.3f}"
    peak = f"a = {data['grid'][np.argmax(data['curve'])]:.3f}, Q = {data['curve'].max():.3f}"
    print(f"wrote {args.out}; greedy wire {best}: {wire}; interpolation maximum on the grid: {peak}")


if __name__ == "__main__":
    main()
