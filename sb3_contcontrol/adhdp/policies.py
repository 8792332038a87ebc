"""Policies of ADHDP: an actor A(s) and an action-value critic Q(s, a)."""

from typing import Any

from torch import nn

from sb3_contcontrol.common.policies import ActionValueCritic, ActorCriticPolicy

ACTOR_OUTPUTS = ("tanh", "linear")


class ADHDPPolicy(ActorCriticPolicy):
    """Actor A(s) and an action-value critic Q(s, a), as in Prokhorov and Wunsch's ADHDP.

    ``net_arch`` is a list for both networks or ``dict(pi=[...], qf=[...])``. With target
    networks, both the actor and the critic have a target copy.

    ``actor_output`` is the actor's output layer: ``"tanh"`` (the default, as DDPG's), which
    keeps A(s) inside the action range, or ``"linear"``, the thesis's, whose output can drift
    outside it, where the critic has never seen an action: on the tracking task that actor
    runs to a corner and stays there (the ladder in docs/adhdp.md; experiments/results/ladder-adhdp.md).
    An explicit ``actor_output_activation`` (any module class, or None for linear) wins over it.
    Takes the other keywords of :class:`sb3_contcontrol.common.policies.ActorCriticPolicy`.

    :param actor_output: ``"tanh"`` or ``"linear"`` (the thesis's)
    """

    critic_class = ActionValueCritic
    critic_key = "qf"
    actor_has_target = True

    def __init__(self, *args: Any, actor_output: str = "tanh", **kwargs: Any) -> None:
        if actor_output not in ACTOR_OUTPUTS:
            raise ValueError(f"actor_output={actor_output!r} is unknown: expected one of {ACTOR_OUTPUTS}")
        if "actor_output_activation" not in kwargs:
            kwargs["actor_output_activation"] = nn.Tanh if actor_output == "tanh" else None
        super().__init__(*args, **kwargs)


MlpPolicy = ADHDPPolicy
