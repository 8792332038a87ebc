"""Policies of ADHDP: an actor A(s) and an action-value critic Q(s, a)."""

from sb3_contcontrol.common.policies import ActionValueCritic, ActorCriticPolicy


class ADHDPPolicy(ActorCriticPolicy):
    """Actor A(s) and an action-value critic Q(s, a), as in Prokhorov and Wunsch's ADHDP.

    ``net_arch`` is a list for both networks or ``dict(pi=[...], qf=[...])``. With target
    networks, both the actor and the critic have a target copy.
    Takes the keywords of :class:`sb3_contcontrol.common.policies.ActorCriticPolicy`.
    """

    critic_key = "qf"
    actor_has_target = True

    def _make_critic(self) -> ActionValueCritic:
        features_extractor = self.make_features_extractor()
        return ActionValueCritic(
            self.observation_space,
            self.action_space,
            net_arch=self.critic_net_arch,
            features_extractor=features_extractor,
            features_dim=features_extractor.features_dim,
            activation_fn=self.activation_fn,
            normalize_images=self.normalize_images,
        ).to(self.device)


MlpPolicy = ADHDPPolicy
