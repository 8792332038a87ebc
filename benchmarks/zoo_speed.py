"""Training speed through ``python -m sb3_contcontrol.zoo train`` against the benchmark harness's build
of the same entry, one process alone and two side by side.

    python -m benchmarks.zoo_speed --algo cai --env ThesisTrackingObstacle-v0 --steps 20000 --rounds 3 \\
        --out benchmarks/results/zoo-speed.json
    python -m benchmarks.zoo_speed --table benchmarks/results/zoo-speed.json

Three ways of training the shipped entry of ``--algo`` on ``--env`` (thesis mode), each in a fresh
process:

- ``harness``: the model the harness builds (:func:`sb3_contcontrol.zoo.build_model`), torch set to one
  thread, ``model.learn``;
- ``zoo``: ``python -m sb3_contcontrol.zoo train`` with no thread option (the front passes
  ``--num-threads 1`` on the CPU), no periodic evaluation;
- ``zoo, torch default threads``: the same with ``--num-threads -1``, rl-zoo3's own default (torch's
  thread count is left alone), which is how the zoo ran before the front set one thread.

Each process times its own training call, ``model.learn`` (the zoo's ``ExperimentManager.learn``, which
calls it), in CPU-seconds of the process (every thread's, user and system) and in wall-seconds, so imports,
env and model construction and the zoo's saving are left out. *Alone*: one process on the machine; *side
by side*: two identical processes started together (each measured on its own). The ways run in turns
within each round, and each figure is the median over rounds; the ratio columns divide by the harness's
figure in the same round and setting.
"""

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from benchmarks.atomic import write_json
from benchmarks.compute import commit
from benchmarks.scoring import speed_probe

WAYS = ("harness", "zoo", "zoo, torch default threads")
SETTINGS = {"alone": 1, "side by side": 2}

# Both ways print "TRAINED <cpu seconds> <wall seconds>" when their training call returns.
TIMER = """
import time
def timed(learn):
    def wrapper(*args, **kwargs):
        cpu, wall = time.process_time(), time.perf_counter()
        result = learn(*args, **kwargs)
        print("TRAINED", time.process_time() - cpu, time.perf_counter() - wall, flush=True)
        return result
    return wrapper
"""

HARNESS_CODE = (
    TIMER
    + """
import sys, torch
torch.set_num_threads(1)
from sb3_contcontrol.zoo import build_model
from sb3_contcontrol.zoo.config import config_file
algo, env_id, steps = sys.argv[1], sys.argv[2], int(sys.argv[3])
model, _ = build_model(algo, env_id, config_file(algo, "thesis"), seed=0, n_timesteps=steps)
timed(model.learn)(steps)
"""
)

ZOO_CODE = (
    TIMER
    + """
import runpy, sys
from rl_zoo3.exp_manager import ExperimentManager
ExperimentManager.learn = timed(ExperimentManager.learn)
sys.argv = ["sb3_contcontrol.zoo", *sys.argv[1:]]
runpy.run_module("sb3_contcontrol.zoo", run_name="__main__")
"""
)


def command(way: str, algo: str, env_id: str, steps: int, folder: str) -> list[str]:
    """The command line of one process of ``way`` training ``steps`` steps."""
    if way == "harness":
        return [sys.executable, "-c", HARNESS_CODE, algo, env_id, str(steps)]
    zoo = [sys.executable, "-c", ZOO_CODE, "train", "--algo", algo, "--env", env_id, "--mode", "thesis"]
    zoo += ["-n", str(steps), "--seed", "0", "--eval-freq", "-1", "-f", folder, "--verbose", "0"]
    return zoo + (["--num-threads", "-1"] if way == "zoo, torch default threads" else [])


def training_speed(way: str, setting: str, algo: str, env_id: str, steps: int) -> list[dict[str, float]]:
    """Steps per CPU-second and per wall-second of the training call, for each process of the setting."""
    with tempfile.TemporaryDirectory() as folder:
        commands = [command(way, algo, env_id, steps, f"{folder}/{i}") for i in range(SETTINGS[setting])]
        processes = [
            subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for cmd in commands
        ]
        outputs = [process.communicate() for process in processes]
    speeds = []
    for cmd, process, (out, err) in zip(commands, processes, outputs, strict=True):
        timed = [line.split() for line in out.splitlines() if line.startswith("TRAINED ")]
        if process.returncode != 0 or len(timed) != 1:
            raise RuntimeError(f"{' '.join(cmd[3:])}: exit {process.returncode}, {len(timed)} timings\n{err}")
        cpu, wall = float(timed[0][1]), float(timed[0][2])
        speeds.append({"cpu": steps / cpu, "wall": steps / wall})
    return speeds


def table(record: dict[str, Any]) -> str:
    """The table of one measurement (``--out``'s record)."""
    lines = [
        f"`{record['algo']}` on {record['env']}, thesis mode, {record['steps']:,} steps x {record['rounds']} rounds; "
        f"measured {record['date']} (commit {record['commit']}, speed_probe {min(record['speed_probe']):.3f} s)",
        "",
        "| way | setting | steps/CPU-s | ratio to harness | steps/wall-s | ratio to harness |",
        "|---|---|---|---|---|---|",
    ]
    for setting in SETTINGS:
        base = record["rounds_data"]["harness"][setting]
        for way in WAYS:
            rounds = record["rounds_data"][way][setting]
            cells = []
            for key in ("cpu", "wall"):
                values = [statistics.mean(p[key] for p in procs) for procs in rounds]
                ratios = [value / statistics.mean(p[key] for p in ref) for value, ref in zip(values, base, strict=True)]
                cells += [f"{statistics.median(values):,.0f}", f"{statistics.median(ratios):.2f}"]
            lines.append(f"| {way} | {setting} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--algo", default="cai", help="a thesis algorithm's zoo name (default cai)")
    parser.add_argument("--env", default="ThesisTrackingObstacle-v0")
    parser.add_argument("--steps", type=int, default=20000, help="timed training steps (default 20000)")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--out", type=Path, help="keep the measurement in this JSON file")
    parser.add_argument("--table", type=Path, metavar="FILE", help="instead: print the table of a file --out wrote")
    args = parser.parse_args(argv)
    if args.table is not None:
        print(table(json.loads(args.table.read_text())), end="")
        return
    if args.steps < 1 or args.rounds < 1:
        parser.error(f"--steps and --rounds must be positive integers, got {args.steps} and {args.rounds}")
    probe = speed_probe()
    data: dict[str, dict[str, list]] = {way: {setting: [] for setting in SETTINGS} for way in WAYS}
    for round_index in range(args.rounds):
        for setting in SETTINGS:
            for way in WAYS:
                data[way][setting].append(training_speed(way, setting, args.algo, args.env, args.steps))
                cpu = statistics.mean(p["cpu"] for p in data[way][setting][-1])
                print(f"round {round_index + 1}, {setting}, {way}: {cpu:,.0f} steps/CPU-s", flush=True)
    record = {
        "algo": args.algo,
        "env": args.env,
        "steps": args.steps,
        "rounds": args.rounds,
        "date": time.strftime("%Y-%m-%d"),
        "commit": commit(),
        "speed_probe": [probe, speed_probe()],
        "rounds_data": data,
    }
    print()
    print(table(record), end="")
    if args.out is not None:
        write_json(args.out, record)


if __name__ == "__main__":
    main()
