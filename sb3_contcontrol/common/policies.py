"""Networks shared by the methods: a deterministic actor, a state-value critic, and a policy
that holds an actor, a critic and (optionally) their target copies."""

from typing import Any

import numpy as np
import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BaseModel, BasePolicy
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, FlattenExtractor, create_mlp
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from torch import nn

DEFAULT_NET_ARCH = [64, 64]


class MLP(nn.Sequential):
    """``nn.Sequential`` that calls each layer's ``forward`` directly.

    The result is the same; what is skipped is the per-layer hook dispatch of ``nn.Module.__call__``,
    which costs more than the arithmetic in the small networks of thesis mode (batch size 1).
    Hooks registered on the individual layers are therefore not run.
    """

    def forward(self, x: th.Tensor) -> th.Tensor:
        for layer in self:
            x = layer.forward(x)
        return x


class Actor(BasePolicy):
    """A(s): one action per state, in SB3's scaled action space [-1, 1]^d.

    The output layer is linear, as in the thesis: the actor may step outside [-1, 1] during
    learning (the executed and the greedy action are clipped). Pass ``output_activation=nn.Tanh``
    to squash it instead.

    :param observation_space: the observation space
    :param action_space: the (Box) action space
    :param net_arch: hidden layer sizes
    :param features_extractor: the network that turns observations into features
    :param features_dim: number of features
    :param activation_fn: activation after each hidden layer
    :param output_activation: optional module class applied to the output (e.g. ``nn.Tanh``)
    :param normalize_images: whether to divide image observations by 255
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        net_arch: list[int],
        features_extractor: BaseFeaturesExtractor,
        features_dim: int,
        activation_fn: type[nn.Module] = nn.Tanh,
        output_activation: type[nn.Module] | None = None,
        normalize_images: bool = True,
    ) -> None:
        # squash_output=True tells SB3 that the output lives in [-1, 1] and is unscaled at the edge.
        super().__init__(
            observation_space,
            action_space,
            features_extractor=features_extractor,
            normalize_images=normalize_images,
            squash_output=True,
        )
        self.net_arch = net_arch
        self.features_dim = features_dim
        self.activation_fn = activation_fn
        self.output_activation = output_activation
        layers = create_mlp(features_dim, self._output_dim(), net_arch, activation_fn)
        if output_activation is not None:
            layers.append(output_activation())
        self.mu = MLP(*layers)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            net_arch=self.net_arch,
            features_dim=self.features_dim,
            activation_fn=self.activation_fn,
            output_activation=self.output_activation,
            features_extractor=self.features_extractor,
        )
        return data

    def _output_dim(self) -> int:
        """Size of the network's output: one number per action dimension."""
        return int(self.action_space.shape[0])

    def from_net_output(self, output: th.Tensor) -> th.Tensor:
        """A(s) from the output of ``mu`` (the identity here; an interpolating actor interpolates)."""
        return output

    def forward(self, obs: th.Tensor) -> th.Tensor:
        return self.from_net_output(self.mu(self.extract_features(obs, self.features_extractor)))

    def _predict(self, observation: PyTorchObs, deterministic: bool = False) -> th.Tensor:
        return self(observation).clamp(-1.0, 1.0)


class Critic(BaseModel):
    """An MLP critic: V(s) by default, Q(s, a) in the subclass that also takes the action.

    :param observation_space: the observation space
    :param action_space: the (Box) action space
    :param net_arch: hidden layer sizes
    :param features_extractor: the network that turns observations into features
    :param features_dim: number of features
    :param activation_fn: activation after each hidden layer
    :param normalize_images: whether to divide image observations by 255
    """

    takes_action = False

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        net_arch: list[int],
        features_extractor: BaseFeaturesExtractor,
        features_dim: int,
        activation_fn: type[nn.Module] = nn.Tanh,
        normalize_images: bool = True,
    ) -> None:
        super().__init__(
            observation_space,
            action_space,
            features_extractor=features_extractor,
            normalize_images=normalize_images,
        )
        input_dim = features_dim + (int(action_space.shape[0]) if self.takes_action else 0)
        self.value_net = MLP(*create_mlp(input_dim, 1, net_arch, activation_fn))


class StateValueCritic(Critic):
    """V(s): the state-value critic of Critic Actor Improvement, learnt by TD(0) (eq. 3.4)."""

    def forward(self, obs: th.Tensor) -> th.Tensor:
        return self.value_net(self.extract_features(obs, self.features_extractor))


class ActionValueCritic(Critic):
    """Q(s, a): an action-value critic on the concatenation of the state's features and the action."""

    takes_action = True

    def forward(self, obs: th.Tensor, actions: th.Tensor) -> th.Tensor:
        features = self.extract_features(obs, self.features_extractor)
        return self.value_net(th.cat((features, actions), dim=1))


def is_integer(value: Any) -> bool:
    """A Python or NumPy integer, not a bool: what a count or a size may be."""
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool)


def hidden_sizes(value: Any, name: str = "net_arch") -> list[int]:
    """``value`` as a list of hidden layer sizes, or a ValueError naming ``name``: a list (or tuple) of
    integers >= 1, possibly empty (no hidden layer)."""
    if not (isinstance(value, (list, tuple)) and all(is_integer(size) and size >= 1 for size in value)):
        raise ValueError(f"{name}={value!r} is not a list of hidden layer sizes: expected integers >= 1, e.g. [64, 64]")
    return [int(size) for size in value]


def split_net_arch(net_arch: list[int] | dict[str, list[int]] | None, critic_key: str) -> tuple[list[int], list[int]]:
    """Hidden sizes (actor, critic) from a list (both the same) or a dict with ``pi`` and ``critic_key``."""
    if net_arch is None:
        return list(DEFAULT_NET_ARCH), list(DEFAULT_NET_ARCH)
    if isinstance(net_arch, dict):
        missing = {"pi", critic_key} - set(net_arch)
        if missing:
            raise ValueError(f"net_arch={net_arch!r} lacks {sorted(missing)}: expected keys 'pi' and {critic_key!r}")
        return hidden_sizes(net_arch["pi"], "net_arch['pi']"), hidden_sizes(
            net_arch[critic_key], f"net_arch[{critic_key!r}]"
        )
    sizes = hidden_sizes(net_arch)
    return sizes, list(sizes)


class ThesisPolicy(BasePolicy):
    """What the methods' policies share: SB3's BasePolicy with the action in [-1, 1] (unscaled at
    the edge), the common constructor fields, optional target networks, a cheap ``set_training_mode``.

    :param observation_space: the observation space
    :param action_space: the (Box) action space
    :param activation_fn: activation after each hidden layer (tanh: our reading of the thesis, which names none)
    :param use_target_networks: keep Polyak-averaged target copies for bootstrapping (replay mode)
    :param features_extractor_class: features extractor to use
    :param features_extractor_kwargs: keyword arguments for the features extractor
    :param normalize_images: whether to divide image observations by 255
    :param optimizer_class: the optimizer of replay mode (thesis mode uses plain SGD)
    :param optimizer_kwargs: keyword arguments for the optimizer (None with Adam: ``foreach=True``)
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        activation_fn: type[nn.Module] = nn.Tanh,
        use_target_networks: bool = False,
        features_extractor_class: type[BaseFeaturesExtractor] = FlattenExtractor,
        features_extractor_kwargs: dict[str, Any] | None = None,
        normalize_images: bool = True,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
    ) -> None:
        if optimizer_kwargs is None and optimizer_class is th.optim.Adam:
            # Adam's multi-tensor implementation: on CPU the same numbers as its per-tensor loop, faster.
            optimizer_kwargs = {"foreach": True}
        super().__init__(
            observation_space,
            action_space,
            features_extractor_class,
            features_extractor_kwargs,
            optimizer_class=optimizer_class,
            optimizer_kwargs=optimizer_kwargs,
            normalize_images=normalize_images,
            squash_output=True,
        )
        self.activation_fn = activation_fn
        self.use_target_networks = use_target_networks

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            activation_fn=self.activation_fn,
            use_target_networks=self.use_target_networks,
            lr_schedule=self._dummy_schedule,
            optimizer_class=self.optimizer_class,
            optimizer_kwargs=self.optimizer_kwargs,
            features_extractor_class=self.features_extractor_class,
            features_extractor_kwargs=self.features_extractor_kwargs,
        )
        return data

    def forward(self, observation: PyTorchObs, deterministic: bool = False) -> th.Tensor:
        return self._predict(observation, deterministic=deterministic)

    def set_training_mode(self, mode: bool) -> None:
        """``nn.Module.train(mode)``, which SB3 calls at every collection step and every update.

        Only when the mode changes; and when no module overrides ``train()``, by setting each module's
        ``training`` flag from a list made once, which is what the recursive walk does, at a fraction
        of its cost (in replay mode the mode flips twice a step). A module added to the policy after
        the first call is not in the list: call ``train()`` itself then."""
        if mode == self.training:
            return
        modules = getattr(self, "_training_flag_modules", None)
        if modules is None:
            modules = list(self.modules())
            if any(type(module).train is not nn.Module.train for module in modules):
                super().set_training_mode(mode)
                return
            self._training_flag_modules = modules
        for module in modules:
            vars(module)["training"] = mode  # what nn.Module.__setattr__ does for it, without its checks


class ActorCriticPolicy(ThesisPolicy):
    """An actor A(s), a critic, their optimizers and, with ``use_target_networks``, target copies.

    Subclasses say which actor (``actor_class``, with ``_actor_kwargs``) and critic (``critic_class``,
    and the ``net_arch`` key ``critic_key`` of its hidden sizes) and whether the actor has a target
    copy (``actor_has_target``).
    The greedy action is the actor's output clipped to [-1, 1].

    :param observation_space: the observation space
    :param action_space: the (Box) action space
    :param lr_schedule: learning-rate schedule of the optimizers (the algorithm sets each one's rate)
    :param net_arch: hidden sizes, a list for both networks or a dict with ``pi`` and the critic's key
    :param activation_fn: activation after each hidden layer (tanh: our reading of the thesis, which names none)
    :param actor_output_activation: optional module class on the actor's output (e.g. ``nn.Tanh``)
    :param use_target_networks: keep Polyak-averaged target copies for bootstrapping (replay mode)
    :param features_extractor_class: features extractor to use
    :param features_extractor_kwargs: keyword arguments for the features extractor
    :param normalize_images: whether to divide image observations by 255
    :param optimizer_class: the optimizer of replay mode (thesis mode uses plain SGD)
    :param optimizer_kwargs: keyword arguments for the optimizer
    """

    actor_class: type[Actor] = Actor
    critic_class: type[Critic] = StateValueCritic
    critic_key = "vf"
    actor_has_target = False

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        net_arch: list[int] | dict[str, list[int]] | None = None,
        activation_fn: type[nn.Module] = nn.Tanh,
        actor_output_activation: type[nn.Module] | None = None,
        use_target_networks: bool = False,
        features_extractor_class: type[BaseFeaturesExtractor] = FlattenExtractor,
        features_extractor_kwargs: dict[str, Any] | None = None,
        normalize_images: bool = True,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
    ) -> None:
        super().__init__(
            observation_space,
            action_space,
            activation_fn=activation_fn,
            use_target_networks=use_target_networks,
            features_extractor_class=features_extractor_class,
            features_extractor_kwargs=features_extractor_kwargs,
            normalize_images=normalize_images,
            optimizer_class=optimizer_class,
            optimizer_kwargs=optimizer_kwargs,
        )
        self.net_arch = net_arch
        self.actor_net_arch, self.critic_net_arch = split_net_arch(net_arch, self.critic_key)
        self.actor_output_activation = actor_output_activation
        self.actor_target: Actor | None = None
        self.critic_target: Critic | None = None
        self._build(lr_schedule)

    def _build(self, lr_schedule: Schedule) -> None:
        self.actor = self._make_actor()
        self.actor.optimizer = self.optimizer_class(self.actor.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs)  # type: ignore[call-arg]
        self.critic = self._make_critic()
        self.critic.optimizer = self.optimizer_class(
            self.critic.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs
        )  # type: ignore[call-arg]
        if self.use_target_networks:
            self.critic_target = self._make_critic()
            self.critic_target.load_state_dict(self.critic.state_dict())
            self.critic_target.set_training_mode(False)
            if self.actor_has_target:
                self.actor_target = self._make_actor()
                self.actor_target.load_state_dict(self.actor.state_dict())
                self.actor_target.set_training_mode(False)

    def _actor_kwargs(self) -> dict[str, Any]:
        """Keywords of ``actor_class`` beyond those every actor takes."""
        return {"output_activation": self.actor_output_activation}

    def _make_actor(self) -> Actor:
        features_extractor = self.make_features_extractor()
        return self.actor_class(
            self.observation_space,
            self.action_space,
            net_arch=self.actor_net_arch,
            features_extractor=features_extractor,
            features_dim=features_extractor.features_dim,
            activation_fn=self.activation_fn,
            normalize_images=self.normalize_images,
            **self._actor_kwargs(),
        ).to(self.device)

    def _make_critic(self) -> Critic:
        features_extractor = self.make_features_extractor()
        return self.critic_class(
            self.observation_space,
            self.action_space,
            net_arch=self.critic_net_arch,
            features_extractor=features_extractor,
            features_dim=features_extractor.features_dim,
            activation_fn=self.activation_fn,
            normalize_images=self.normalize_images,
        ).to(self.device)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(net_arch=self.net_arch, actor_output_activation=self.actor_output_activation)
        return data

    def _predict(self, observation: PyTorchObs, deterministic: bool = False) -> th.Tensor:
        return self.actor._predict(observation)
