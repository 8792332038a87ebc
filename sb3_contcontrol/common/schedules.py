"""Schedules of the remaining progress (1 at the start of ``learn``, 0 at its end), as SB3's.

The thesis decays both epsilon (exploration) and p (the chance of skipping an actor update)
*exponentially* over the run, from 1 to 0.01 (sections 3.3 and 3.4.2).
"""

import math


class ExponentialSchedule:
    """Decays exponentially from ``start`` to ``end`` over the first ``end_fraction`` of the run.

    value(t) = start · (end / start) ^ min(1, t / (end_fraction · T)), with t / T = 1 - progress_remaining.

    :param start: value at the start of the run (> 0)
    :param end: value reached at ``end_fraction`` of the run and kept after it (> 0)
    :param end_fraction: fraction of the run over which the value decays, in (0, 1]
    """

    def __init__(self, start: float, end: float, end_fraction: float = 1.0) -> None:
        if not (math.isfinite(start) and start > 0):
            raise ValueError(f"start={start!r} is out of range: expected a number > 0")
        if not (math.isfinite(end) and end > 0):
            raise ValueError(f"end={end!r} is out of range: expected a number > 0")
        if not (0 < end_fraction <= 1):
            raise ValueError(f"end_fraction={end_fraction!r} is out of range: expected a number in (0, 1]")
        self.start = float(start)
        self.end = float(end)
        self.end_fraction = float(end_fraction)
        self._log_ratio = math.log(self.end / self.start)

    def __call__(self, progress_remaining: float) -> float:
        elapsed = min(1.0, max(0.0, (1.0 - progress_remaining) / self.end_fraction))
        return self.start * math.exp(self._log_ratio * elapsed)

    def __repr__(self) -> str:
        return f"ExponentialSchedule(start={self.start}, end={self.end}, end_fraction={self.end_fraction})"


class DelayedActorUpdates:
    """The thesis's delayed actor updates: the actor is updated with probability 1 - p(t).

    p decays exponentially from ``initial_skip`` to ``final_skip`` (1 to 0.01 in the thesis), so
    early in the run, while the critic is still poor, the actor is hardly ever moved (3.4.2).
    Pass an instance as ``actor_update_probability``.

    :param initial_skip: p at the start of the run
    :param final_skip: p at ``end_fraction`` of the run and after
    :param end_fraction: fraction of the run over which p decays, in (0, 1]
    """

    def __init__(self, initial_skip: float = 1.0, final_skip: float = 0.01, end_fraction: float = 1.0) -> None:
        for name, value in (("initial_skip", initial_skip), ("final_skip", final_skip)):
            if not (0 < value <= 1):
                raise ValueError(f"{name}={value!r} is out of range: expected a probability in (0, 1]")
        self.skip_probability = ExponentialSchedule(initial_skip, final_skip, end_fraction)

    def __call__(self, progress_remaining: float) -> float:
        return 1.0 - self.skip_probability(progress_remaining)

    def __repr__(self) -> str:
        p = self.skip_probability
        return f"DelayedActorUpdates(initial_skip={p.start}, final_skip={p.end}, end_fraction={p.end_fraction})"
