"""What a new user gets: ``X("MlpPolicy", "ThesisCartPole-v0").learn()``, every default, for each class.

    python -m experiments.defaults --seeds 5 --jobs 2

No hyperparameter file, no preset: the constructor's defaults (replay mode), the default
budget of ``learn()`` (100,000 steps) and the task's default (failure) reward. Each run's greedy
policy is scored on the 10 evaluation episodes of ``benchmarks.scoring`` (balanced steps); the
runs go to ``--out`` one JSON line each, with the commit they ran at and ``defaults_digest``, a hash
of the defaults that shaped them (:func:`defaults_digest`). A finished run is not run again; after a
default changes, the same command runs the class again, and its table shows only the runs made with
today's defaults. Runs saved before the digest existed (up to session 29) carry none: they count as
finished and the table shows them apart, as "no digest" (their commit says what they ran).

A candidate for a new default is tried with ``--set key=json`` (constructor keywords, e.g.
``--set actor_rule='"gradient"'``), on tuning seeds (``--first-seed 100``), before the default
changes; its runs carry their ``overrides``, and the table shows the defaults only:

    python -m experiments.defaults --classes InterpolatingActors --set actor_rule='"gradient"' \
        --first-seed 100 --seeds 2

``policy_kwargs`` may be given as rl-zoo3 writes it, a string (``--set
policy_kwargs='"dict(activation_fn=nn.ReLU)"'``): it is parsed as the zoo's files are, without eval.

``--curve-every N`` also scores the greedy policy every N steps during training (3 of the evaluation
episodes) and counts, over each N steps, how the training episodes ended (the cart past |x| = 2.4,
the pole past 12 degrees, or the 1000 steps): the run's ``curve`` and ``endings``. It shows a policy
that balanced and then lost it, which the final score alone cannot:

    python -m experiments.defaults --classes ADHDP --seeds 1 --first-seed 2 --curve-every 5000 \\
        --out experiments/results/defaults-cartpole-curves.jsonl

``--classes DDPG`` is the reference for ADHDP's row: SB3's DDPG set up as ADHDP's defaults are (its
networks, Gaussian exploration N(0, σ²) with ADHDP's σ, its n-step return and learning-rate schedule;
every other default is already the same, which a test checks), trained for the same 100,000 steps.
Where it fails as ADHDP does, the defaults' method fails, not this project's implementation of it.
"""

import argparse
import functools
import hashlib
import json
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np

from benchmarks.learning import append, assignment, load

CLASSES = ("WireFitting", "ADHDP", "InterpolatingActors", "CAI")
REFERENCES = ("DDPG",)
STEPS = 100_000  # the budget of the thesis methods' learn()
TASK = "ThesisCartPole-v0"
RESULTS = Path(__file__).parent / "results"


METHODS = {"WireFitting": "WF", "ADHDP": "ADHDP", "InterpolatingActors": "IA", "CAI": "CAI", "DDPG": "DDPG"}
NO_DIGEST = "no digest"  # the table's name for runs saved before records carried one


@functools.cache
def defaults_digest(name: str) -> str:
    """A hash of what shapes a plain run of ``name`` beyond ``--set``: its constructors' and policy's keyword
    defaults (:func:`benchmarks.configs.constructor_defaults`) and the n-step return its ``n_steps`` default
    resolves to in replay mode (:func:`~sb3_contcontrol.common.off_policy.plain_n_steps`, set in the
    constructor's body). DDPG's reference takes ADHDP's defaults too (:func:`ddpg_as_adhdp`)."""
    import ast

    from benchmarks.configs import constructor_defaults
    from sb3_contcontrol.common.off_policy import plain_n_steps

    def shaping(method: str) -> dict[str, str]:
        found = constructor_defaults(method)
        if "algorithm.online" in found:  # the thesis's classes: n_steps=None is resolved by mode
            n_steps = ast.literal_eval(found["algorithm.n_steps"])
            found["resolved.n_steps"] = repr(plain_n_steps(n_steps, ast.literal_eval(found["algorithm.online"])))
        return found

    if name not in METHODS:
        raise ValueError(f"class={name!r} is not one of {list(METHODS)}")
    data = {name: shaping(METHODS[name])}
    if name in REFERENCES:
        data["ADHDP"] = shaping("ADHDP")
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]


def made_with(record: dict) -> str:
    """Whose defaults ``record`` ran with: "today's" (its digest is the one of the code now), ``NO_DIGEST``
    (saved before records carried one) or "other" (made before a default changed)."""
    if "defaults_digest" not in record:
        return NO_DIGEST
    return "today's" if record["defaults_digest"] == defaults_digest(record["class"]) else "other"


def commit() -> str:
    import subprocess

    result = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True, cwd=RESULTS)
    return result.stdout.strip() or "unknown"


def constructor_kwargs(overrides: dict | None) -> dict:
    """The candidate's keywords for the constructor: a ``policy_kwargs`` string parsed as in the zoo's files."""
    from sb3_contcontrol.zoo.config import parse_policy_kwargs

    kwargs = dict(overrides or {})
    if isinstance(kwargs.get("policy_kwargs"), str):
        kwargs["policy_kwargs"] = parse_policy_kwargs(kwargs["policy_kwargs"], "--set")
    return kwargs


def ddpg_as_adhdp() -> dict:
    """DDPG's keywords that make it ADHDP's plain constructor: ADHDP's networks, its Gaussian exploration,
    its n-step return and its (decaying) learning rate."""
    from stable_baselines3.common.noise import NormalActionNoise

    from sb3_contcontrol import ADHDP

    adhdp = ADHDP("MlpPolicy", TASK)  # read off a plain constructor, so the two cannot drift apart
    n_actions = adhdp.action_space.shape[0]
    noise = NormalActionNoise(np.zeros(n_actions), np.full(n_actions, adhdp.exploration_std))
    return {
        "action_noise": noise,
        "policy_kwargs": {"net_arch": list(adhdp.actor.net_arch)},
        "n_steps": adhdp.n_steps,
        "learning_rate": adhdp.learning_rate,
    }


def training_monitor(every: int):
    """A callback that records the greedy curve and the training episodes' endings every ``every`` steps."""
    from stable_baselines3.common.callbacks import BaseCallback

    from benchmarks.scoring import evaluate

    class Monitor(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.curve: list[list[float]] = []
            self.endings: list[list[int]] = []
            self._block = [0, 0, 0]  # the cart out, the pole down, the episode's 1000 steps

        def _on_step(self) -> bool:
            for done, info in zip(self.locals["dones"], self.locals["infos"], strict=True):
                if done:
                    if info.get("TimeLimit.truncated", False):
                        self._block[2] += 1
                    elif abs(info["terminal_observation"][0]) > 1.0:  # x / 2.4 past 1
                        self._block[0] += 1
                    else:
                        self._block[1] += 1
            if self.num_timesteps % every == 0:
                scores = evaluate(self.model, TASK, n_episodes=3)
                self.curve.append([self.num_timesteps, float(scores.mean())])
                self.endings.append([self.num_timesteps, *self._block])
                self._block = [0, 0, 0]
            return True

    return Monitor()


def run(name: str, seed: int, overrides: dict | None = None, curve_every: int = 0) -> dict:
    import torch as th

    import sb3_contcontrol
    from benchmarks.scoring import evaluate

    th.set_num_threads(1)
    start = time.perf_counter()
    monitor = training_monitor(curve_every) if curve_every else None
    if name in REFERENCES:
        from stable_baselines3 import DDPG

        model = DDPG("MlpPolicy", TASK, seed=seed, **{**ddpg_as_adhdp(), **constructor_kwargs(overrides)})
        model.learn(STEPS, callback=monitor)
    else:
        model = getattr(sb3_contcontrol, name)("MlpPolicy", TASK, seed=seed, **constructor_kwargs(overrides))
        model.learn(callback=monitor)
    scores = evaluate(model, TASK, n_episodes=10)
    extra = {"curve": monitor.curve, "endings": monitor.endings} if monitor else {}
    return {
        "class": name,
        "task": TASK,
        "seed": seed,
        "overrides": overrides or {},
        "steps": model.num_timesteps,
        "commit": commit(),
        "defaults_digest": defaults_digest(name),
        "final_scores": scores.tolist(),
        "final_score": float(scores.mean()),
        "seconds": time.perf_counter() - start,
        **extra,
    }


def plan(records: list[dict], classes: list[str], seeds: range, overrides: dict) -> list[tuple[str, int]]:
    """The (class, seed) runs not yet on file with these overrides and today's defaults (:func:`made_with`;
    a run saved without a digest counts as on file)."""
    shown = json.dumps(overrides, sort_keys=True)
    done = {
        (r["class"], r["seed"], json.dumps(r.get("overrides", {}), sort_keys=True))
        for r in records
        if made_with(r) != "other"
    }
    return [(name, seed) for name in classes for seed in seeds if (name, seed, shown) not in done]


def table(records: list[dict]) -> str:
    """The defaults' scores per class: evaluation seeds (below 100) and no overrides only, today's defaults
    (:func:`made_with`) in the class's row, and the runs saved without a digest in a row of their own; runs
    made with other defaults are only counted, below the table."""
    lines = ["| class | seeds | median | mean ± std | per seed |", "| --- | --- | --- | --- | --- |"]
    other = 0
    for name in (*CLASSES, *REFERENCES):
        runs = [r for r in records if r["class"] == name and not r.get("overrides") and r["seed"] < 100]
        other += sum(made_with(r) == "other" for r in runs)
        for label, kind in ((name, "today's"), (f"{name} ({NO_DIGEST})", NO_DIGEST)):
            kept = sorted((r for r in runs if made_with(r) == kind), key=lambda r: r["seed"])
            if kept:
                scores = np.array([r["final_score"] for r in kept])
                per_seed = ", ".join(f"{s:.0f}" for s in scores)
                lines.append(
                    f"| {label} | {len(kept)} | {np.median(scores):.0f} | {scores.mean():.0f} ± {scores.std():.0f} "
                    f"| {per_seed} |"
                )
    if other:
        lines.append(f"\n{other} runs made with defaults since changed are left out.")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--classes", nargs="+", default=list(CLASSES), choices=[*CLASSES, *REFERENCES])
    parser.add_argument("--seeds", type=int, default=5, help="seeds FIRST .. FIRST + N - 1")
    parser.add_argument("--first-seed", type=int, default=0)
    parser.add_argument("--set", nargs="*", default=[], type=assignment, help="a candidate default, as key=json")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--out", type=Path, default=RESULTS / "defaults-cartpole.jsonl")
    parser.add_argument("--curve-every", type=int, default=0, help="score the greedy policy every N steps (0: never)")
    parser.add_argument("--table", action="store_true", help="only print the table of the runs in --out; run nothing")
    args = parser.parse_args(argv)
    if args.table:
        print(table(load(args.out)))
        return
    if args.curve_every < 0:
        parser.error(f"--curve-every={args.curve_every} is out of range: expected 0 (off) or a number of steps > 0")

    overrides = dict(args.set)
    shown = json.dumps(overrides, sort_keys=True)
    todo = plan(load(args.out), args.classes, range(args.first_seed, args.first_seed + args.seeds), overrides)
    print(f"{len(todo)} runs to do", flush=True)
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for future in as_completed([pool.submit(run, name, seed, overrides, args.curve_every) for name, seed in todo]):
            record = future.result()
            append(args.out, record)
            print(
                f"{record['class']} {shown} seed {record['seed']}: {record['final_score']:.0f}, "
                f"{record['seconds']:.0f} s",
                flush=True,
            )
    print(table(load(args.out)))


if __name__ == "__main__":
    main()
