"""The ADHDP ladder: from SB3's DDPG to this project's ADHDP in replay mode, one change at a time.

    python -m experiments.ladder --seeds 5 --steps 30000

DDPG and ADHDP share the learning rule (a Q critic, an actor that climbs ∂Q/∂a, here both with
replay, Polyak targets and Adam); DDPG learns the tracking task and ADHDP, in the thesis's form,
collapses to a corner action. Each rung below changes one thing from the rung it names, so the
table shows which change decides. Runs are ``benchmarks.learning`` runs (the shipped files with
overrides, scored greedily on the unwrapped task), kept in ``--out``; a finished run is not run
again. The table goes beside ``--out``, as ``experiments/results/ladder-adhdp.md``.
"""

import argparse
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import NamedTuple

import numpy as np

from benchmarks.learning import append, key, load, planned_key, run_one

RESULTS = Path(__file__).parent / "results"
# Every rung names its hidden units: replay mode's ADHDP now defaults to ReLU, the rungs B and C ran with tanh.
RELU_TANH = "dict(net_arch=[64, 64], activation_fn=nn.ReLU, actor_output_activation=nn.Tanh)"
TANH_TANH = "dict(net_arch=[64, 64], activation_fn=nn.Tanh, actor_output_activation=nn.Tanh)"


class Rung(NamedTuple):
    name: str
    change: str
    method: str
    overrides: dict


LINEAR = "dict(net_arch=[64, 64], activation_fn=nn.Tanh, actor_output='linear')"
TANH = {"policy_kwargs": TANH_TANH}
NO_TARGET = {"tau": None}
ONLINE = {"buffer_size": 1, "batch_size": 1, "learning_starts": 0}


def linear(**changes: object) -> dict:
    """Rung C's overrides (the thesis's linear actor output) with one more change."""
    return {"policy_kwargs": LINEAR, **changes}


RUNGS = (
    Rung("DDPG", "SB3's DDPG, baselines/ddpg.yml: ReLU [64, 64], tanh actor output, N(0, 0.1²) noise", "DDPG", {}),
    Rung("A", "ADHDP with DDPG's networks: ReLU hidden, tanh actor output", "ADHDP", {"policy_kwargs": RELU_TANH}),
    Rung("B", "A, with tanh hidden units (replay/adhdp.yml then; ReLU since)", "ADHDP", {"policy_kwargs": TANH_TANH}),
    Rung(
        "B-256",
        "B, with 256 + 256 hidden units",
        "ADHDP",
        {"policy_kwargs": "dict(net_arch=[256, 256], activation_fn=nn.Tanh, actor_output_activation=nn.Tanh)"},
    ),  # fmt: skip
    Rung("C", "B, with a linear actor output (the thesis's ADHDP)", "ADHDP", linear()),
    Rung(
        "C-center", "C, Gaussian noise centred on A(s) instead of clip(A(s))", "ADHDP", linear(exploration_center="raw")
    ),  # fmt: skip
    Rung(
        "C-clipped", "C, ∂Q/∂a of Q(s, clip(A(s))) (zero outside the range)", "ADHDP", linear(actor_gradient="clipped")
    ),  # fmt: skip
    Rung(
        "C-straight",
        "C, ∂Q/∂a at clip(A(s)), passed straight through the clip",
        "ADHDP",
        linear(actor_gradient="straight_through"),
    ),  # fmt: skip
    Rung("C-batch", "C, minibatches of 256", "ADHDP", linear(batch_size=256)),
    Rung("C-beta", "C, actor rate β = α / 10", "ADHDP", linear(actor_learning_rate=0.0001)),
    Rung("C-scale", "C, rewards scaled by 0.1", "ADHDP", linear(reward_scale=0.1)),
    # Toward thesis mode from B, one change a rung: which of replay mode's parts keeps ADHDP learning.
    Rung(
        "D",
        "B, no target networks (τ = None): the target bootstraps from the critic itself",
        "ADHDP",
        {**TANH, **NO_TARGET},
    ),
    Rung(
        "E",
        "D, no replay: one update a step from that step's transition (buffer and minibatch of 1), Adam kept",
        "ADHDP",
        {**TANH, **NO_TARGET, **ONLINE},
    ),
    Rung("E-relu", "E, with DDPG's ReLU hidden units", "ADHDP", {"policy_kwargs": RELU_TANH, **NO_TARGET, **ONLINE}),
)
TASK = "ThesisTracking-v0"


def table(records: list[dict], seeds: int, steps: int) -> str:
    lines = [
        f"ADHDP ladder on {TASK}, replay mode, {steps:,} steps, seeds 0-{seeds - 1}; greedy policy, mean reward",
        "per step on 10 evaluation episodes (random −4.9, greedy pursuit −0.18).",
        "",
        "| rung | change | final score, mean ± std | seeds better than −1 | per seed |",
        "| --- | --- | --- | --- | --- |",
    ]
    for rung in RUNGS:
        runs = sorted(
            (r for r in records if r["method"] == rung.method and r["overrides"] == rung.overrides),
            key=lambda r: r["seed"],
        )
        runs = [r for r in runs if r["steps"] == steps and r["seed"] < seeds]
        if not runs:  # a rung not run at this budget (--rungs)
            continue
        scores = np.array([r["final_score"] for r in runs if not r.get("failed")])
        summary = f"{scores.mean():.2f} ± {scores.std():.2f}" if len(scores) else "-"
        better = f"{int((scores > -1).sum())}/{len(runs)}"
        per_seed = ", ".join(f"{r['final_score']:.2f}" if not r.get("failed") else "diverged" for r in runs)
        lines.append(f"| {rung.name} | {rung.change} | {summary} | {better} | {per_seed} |")
    return "\n".join(lines) + "\n"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--steps", type=int, default=30_000)
    parser.add_argument("--rungs", nargs="+", default=[rung.name for rung in RUNGS], choices=[r.name for r in RUNGS])
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--out", type=Path, default=RESULTS / "ladder-adhdp.jsonl")
    args = parser.parse_args()

    done = {key(r) for r in load(args.out)}
    todo = [
        (rung, seed)
        for rung in RUNGS
        if rung.name in args.rungs
        for seed in range(args.seeds)
        if planned_key(rung.method, TASK, seed, args.steps, "replay", rung.overrides) not in done
    ]
    print(f"{len(todo)} runs to do ({len(done)} already in {args.out})", flush=True)
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        futures = {
            pool.submit(run_one, rung.method, TASK, seed, args.steps, 10, rung.overrides, "replay"): rung
            for rung, seed in todo
        }
        for future in as_completed(futures):
            record = future.result()
            append(args.out, record)
            print(f"{futures[future].name} seed {record['seed']}: {record['final_score']:.3f}", flush=True)
    text = table(load(args.out), args.seeds, args.steps)
    args.out.with_suffix(".md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
