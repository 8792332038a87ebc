"""Policies of Critic Actor Improvement: an actor A(s) and a state-value critic V(s)."""

from sb3_contcontrol.common.policies import ActorCriticPolicy, StateValueCritic


class CAIPolicy(ActorCriticPolicy):
    """Actor A(s) and state-value critic V(s); with target networks, a target copy of V only.

    ``net_arch`` is a list for both networks or ``dict(pi=[...], vf=[...])``.
    Takes the keywords of :class:`sb3_contcontrol.common.policies.ActorCriticPolicy`.
    """

    critic_class = StateValueCritic
    critic_key = "vf"
    actor_has_target = False


MlpPolicy = CAIPolicy
