"""Is the end of a run only noisy? The greedy policy with the actor's weights averaged over the run's last part.

    python -m experiments.actor_average --seeds 101 102 103 104 105 106 --jobs 2

Thesis-mode CAI on the obstacle task ends chaotically: rounding a setting in its fourth digit moves a
seed's final score by up to 0.39 a step, and a seed's greedy score moves by up to 1.2 between the
evaluations at 90,000 and 100,000 steps (docs/cai.md; ``experiments/results/cai-obstacle-plateau.jsonl``).
If that spread were plain SGD noise around a better policy, averaging the iterates (Polyak and Juditsky
1992; stochastic weight averaging) would score better than the last one.

Each run trains the method with its shipped thesis-mode entry (``--set`` overrides it), keeps beside it,
from each step in ``--from`` on, the uniform mean of the actor's parameters, and an exponential moving
average for each rate in ``--ema``, and at the end scores the greedy policy (the 10 evaluation episodes
of ``benchmarks.scoring``) with the last weights and with each average in their place. The critic and
the training are untouched: an average only replaces the actor that is scored. A diagnosis, not a
shipped option.

Runs go one JSON line each to ``--out``; a run already there with the same settings is not run again.
"""

import argparse
import os
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import numpy as np
import torch as th
from stable_baselines3.common.callbacks import BaseCallback

from benchmarks.learning import append, assignment, build_model, load, recorded_entry
from benchmarks.learning import key as learning_key
from benchmarks.scoring import evaluate
from experiments.obstacle import TASK as OBSTACLE


class ActorAverages(BaseCallback):
    """Averages of the actor's parameters over the run, updated after every step.

    ``uniform[start]`` is the mean of the parameters after each step from ``start`` (exclusive) to the
    run's end; ``ema[rate]`` starts from the first step's parameters and moves ``rate`` of the way to
    each later step's.

    :param starts: the steps after which each uniform mean begins
    :param rates: the exponential averages' rates, each in (0, 1]
    """

    def __init__(self, starts: Sequence[int], rates: Sequence[float]) -> None:
        super().__init__()
        if any(not 0 < rate <= 1 for rate in rates):
            raise ValueError(f"rates={list(rates)}: each must be in (0, 1]")
        if any(start < 0 for start in starts):
            raise ValueError(f"starts={list(starts)}: each must be a step >= 0")
        self.starts = list(starts)
        self.rates = list(rates)
        self._sums: dict[int, list[th.Tensor]] = {}
        self._counts = dict.fromkeys(self.starts, 0)
        self.ema: dict[float, list[th.Tensor]] = {}

    def _current(self) -> list[th.Tensor]:
        return [parameter.detach() for parameter in self.model.policy.actor.parameters()]

    def _on_step(self) -> bool:
        current = self._current()
        for start in self.starts:
            if self.num_timesteps > start:
                sums = self._sums.setdefault(start, [th.zeros_like(p, dtype=th.float64) for p in current])
                for total, parameter in zip(sums, current, strict=True):
                    total.add_(parameter.double())
                self._counts[start] += 1
        for rate in self.rates:
            if rate not in self.ema:
                self.ema[rate] = [parameter.clone() for parameter in current]
            else:
                for average, parameter in zip(self.ema[rate], current, strict=True):
                    average.mul_(1 - rate).add_(parameter, alpha=rate)
        return True

    def uniform(self, start: int) -> list[th.Tensor]:
        """The mean of the actor's parameters over the steps after ``start``."""
        if not self._counts.get(start):
            raise ValueError(f"start={start}: no step after it was averaged (the run ended first)")
        return [(total / self._counts[start]).float() for total in self._sums[start]]


def scored_with(model, parameters: list[th.Tensor], task: str, episodes: int = 10) -> float:
    """The greedy policy's mean score with ``parameters`` in the actor's place; the actor's own are put back."""
    actor = model.policy.actor
    own = [parameter.detach().clone() for parameter in actor.parameters()]
    with th.no_grad():
        for parameter, value in zip(actor.parameters(), parameters, strict=True):
            parameter.copy_(value)
        try:
            return float(np.mean(evaluate(model, task, episodes)))
        finally:
            for parameter, value in zip(actor.parameters(), own, strict=True):
                parameter.copy_(value)


def run(method: str, task: str, seed: int, steps: int, overrides: dict, starts: list[int], rates: list[float]) -> dict:
    """Train one run and score its last actor and each average."""
    th.set_num_threads(1)
    model = build_model(method, task, seed, overrides or None)
    averages = ActorAverages(starts, rates)
    begin = time.perf_counter()
    model.learn(steps, callback=averages)
    return {
        "method": method,
        "task": task,
        "seed": seed,
        "steps": steps,
        "overrides": overrides,
        "settings": recorded_entry(method, task, overrides),
        "final": float(np.mean(evaluate(model, task, 10))),
        "uniform": {str(start): scored_with(model, averages.uniform(start), task) for start in starts},
        "ema": {str(rate): scored_with(model, averages.ema[rate], task) for rate in rates},
        "seconds": time.perf_counter() - begin,
    }


def key(record: dict) -> tuple:
    """A run's identity: ``benchmarks.learning``'s, with the averages it scores."""
    return (*learning_key(record), tuple(sorted(record["uniform"])), tuple(sorted(record["ema"])))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--methods", nargs="+", default=["CAI"], choices=["CAI", "CAI-var"])
    parser.add_argument("--task", default=OBSTACLE)
    parser.add_argument("--seeds", type=int, nargs="+", default=[101, 102, 103])
    parser.add_argument("--steps", type=int, default=100_000)
    parser.add_argument("--from", dest="starts", type=int, nargs="+", default=[50_000, 80_000, 90_000, 95_000])
    parser.add_argument("--ema", type=float, nargs="+", default=[1e-3, 1e-4])
    parser.add_argument("--set", nargs="*", type=assignment, default=[], help="overrides of the file, key=json")
    parser.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--out", type=Path, default=Path("experiments/results/cai-obstacle-actor-average.jsonl"))
    args = parser.parse_args()
    if args.steps <= 0:
        parser.error(f"--steps {args.steps}: expected a number of steps > 0")
    if any(not 0 <= start < args.steps for start in args.starts):
        parser.error(f"--from {args.starts}: expected steps in [0, --steps)")
    if any(not 0 < rate <= 1 for rate in args.ema):
        parser.error(f"--ema {args.ema}: expected rates in (0, 1]")
    if args.jobs <= 0:
        parser.error(f"--jobs {args.jobs}: expected a number of processes > 0")
    overrides = dict(args.set)
    names = (sorted(str(start) for start in args.starts), sorted(str(rate) for rate in args.ema))
    wanted = {
        (method, seed): key(
            {
                "method": method,
                "task": args.task,
                "seed": seed,
                "steps": args.steps,
                "overrides": overrides,
                "settings": recorded_entry(method, args.task, overrides),
                "uniform": dict.fromkeys(names[0]),
                "ema": dict.fromkeys(names[1]),
            }
        )
        for method in args.methods
        for seed in args.seeds
    }
    done = {key(record) for record in load(args.out)}
    todo = [pair for pair, wanted_key in wanted.items() if wanted_key not in done]
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        futures = [
            pool.submit(run, method, args.task, seed, args.steps, overrides, args.starts, args.ema)
            for method, seed in todo
        ]
        for future in as_completed(futures):
            record = future.result()
            append(args.out, record)
            print(f"{record['method']} seed {record['seed']}: last {record['final']:.3f}", flush=True)
    records = [record for record in load(args.out) if key(record) in set(wanted.values())]
    for method in args.methods:
        mine = [record for record in records if record["method"] == method]
        if not mine:
            continue
        print(f"{method} on {args.task}, {len(mine)} seeds, mean greedy score:")
        print(f"  last weights: {np.mean([record['final'] for record in mine]):.3f}")
        for start in names[0]:
            print(f"  uniform mean after step {start}: {np.mean([record['uniform'][start] for record in mine]):.3f}")
        for rate in names[1]:
            print(f"  moving average, rate {rate}: {np.mean([record['ema'][rate] for record in mine]):.3f}")


if __name__ == "__main__":
    main()
