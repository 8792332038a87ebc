"""Policies of ADHDP: an actor A(s) and an action-value critic Q(s, a)."""

from sb3_contcontrol.common.policies import ActionValueCritic, ActorCriticPolicy


class ADHDPPolicy(ActorCriticPolicy):
    """Actor A(s) and an action-value critic Q(s, a), as in Prokhorov and Wunsch's ADHDP.

    ``net_arch`` is a list for both networks or ``dict(pi=[...], qf=[...])``. With target
    networks, both the actor and the critic have a target copy.
    Takes the keywords of :class:`sb3_contcontrol.common.policies.ActorCriticPolicy`.
    """

    critic_class = ActionValueCritic
    critic_key = "qf"
    actor_has_target = True


MlpPolicy = ADHDPPolicy
