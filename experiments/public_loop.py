"""Can thesis mode use SB3's own collection loop (a public method) instead of the copy in
``ThesisOffPolicyAlgorithm.collect_rollouts``, and what would it cost? (experiments/public-loop.md: it
can, and the copy was removed after commit 846f7dc; on later code this compares SB3's loop with itself.)

    python -m experiments.public_loop --steps 5000 --rounds 5 --out experiments/results/public-loop.json

SB3's ``learn()`` with ``train_freq=1`` collects one step (``OffPolicyAlgorithm.collect_rollouts``), returns,
then calls ``train()``. Thesis mode can run on that loop unchanged: ``_store_transition`` and ``train`` are
the hooks it needs, and both are the algorithm's own. The package's copy keeps the loop inside one call
instead. This script builds each variant twice with the same seed, once as shipped and once with SB3's
``collect_rollouts`` put back, checks that both learn the same parameters bit for bit, then times both in
turns within each round (one torch thread) and reports the median over rounds of SB3's loop's steps a
second over the copy's.
"""

import argparse
import json
import statistics
import time
from pathlib import Path

import torch as th
from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm

from sb3_contcontrol import ADHDP, CAI, InterpolatingActors, WireFitting

CLASSES = {"CAI": CAI, "ADHDP": ADHDP, "Wire Fitting": WireFitting, "Interpolating Actors": InterpolatingActors}


def with_public_loop(cls: type) -> type:
    """``cls`` with SB3's own ``collect_rollouts`` (one step a call in thesis mode, then ``learn()``'s
    ``train()``) in place of the package's loop."""
    return type(f"{cls.__name__}PublicLoop", (cls,), {"collect_rollouts": OffPolicyAlgorithm.collect_rollouts})


def build(cls: type, env_id: str, seed: int = 0):
    return cls("MlpPolicy", env_id, **cls.presets["thesis"], seed=seed, policy_kwargs={"net_arch": [64]})


def same_parameters(cls: type, env_id: str, steps: int) -> bool:
    """Whether the two loops learn the same parameters, bit for bit, in ``steps`` steps from one seed."""
    copied, public = build(cls, env_id).learn(steps), build(with_public_loop(cls), env_id).learn(steps)
    pairs = zip(copied.policy.parameters(), public.policy.parameters(), strict=True)
    return all(th.equal(a, b) for a, b in pairs)


def steps_per_second(model, steps: int) -> float:
    start = time.perf_counter()
    model.learn(steps, reset_num_timesteps=False)
    return steps / (time.perf_counter() - start)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--env", default="ThesisCartPole-v0")
    parser.add_argument("--steps", type=int, default=5000, help="timed steps per loop and round")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--check-steps", type=int, default=2000, help="steps of the bit-for-bit check")
    parser.add_argument("--out", type=Path)
    args = parser.parse_args(argv)
    th.set_num_threads(1)
    record = {"env": args.env, "steps": args.steps, "rounds": args.rounds, "date": time.strftime("%Y-%m-%d")}
    print("| variant | same parameters | copy (steps/s) | SB3's loop (steps/s) | SB3's loop / copy |")
    print("|---|---|---|---|---|")
    for name, cls in CLASSES.items():
        same = same_parameters(cls, args.env, args.check_steps)
        models = {"copy": build(cls, args.env), "public": build(with_public_loop(cls), args.env)}
        for model in models.values():
            model.learn(300)  # warm up
        speeds: dict[str, list[float]] = {key: [] for key in models}
        for _ in range(args.rounds):
            for key, model in models.items():
                speeds[key].append(steps_per_second(model, args.steps))
        ratios = [public / copy for public, copy in zip(speeds["public"], speeds["copy"], strict=True)]
        record[name] = {"same_parameters": same, **speeds}
        print(
            f"| {name} | {'yes' if same else 'no'} | {statistics.median(speeds['copy']):.0f} | "
            f"{statistics.median(speeds['public']):.0f} | {statistics.median(ratios):.2f} |",
            flush=True,
        )
    if args.out is not None:
        args.out.write_text(json.dumps(record, indent=1) + "\n")


if __name__ == "__main__":
    main()
