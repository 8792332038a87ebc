"""Policies of Critic Actor Improvement: an actor A(s) and a state-value critic V(s)."""

from sb3_contcontrol.common.policies import ActorCriticPolicy, StateValueCritic


class CAIPolicy(ActorCriticPolicy):
    """Actor A(s) and state-value critic V(s); with target networks, a target copy of V only.

    ``net_arch`` is a list for both networks or ``dict(pi=[...], vf=[...])``.
    Takes the keywords of :class:`sb3_contcontrol.common.policies.ActorCriticPolicy`.
    """

    critic_key = "vf"
    actor_has_target = False

    def _make_critic(self) -> StateValueCritic:
        features_extractor = self.make_features_extractor()
        return StateValueCritic(
            self.observation_space,
            self.action_space,
            net_arch=self.critic_net_arch,
            features_extractor=features_extractor,
            features_dim=features_extractor.features_dim,
            activation_fn=self.activation_fn,
            normalize_images=self.normalize_images,
        ).to(self.device)


MlpPolicy = CAIPolicy
