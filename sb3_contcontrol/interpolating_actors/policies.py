"""Policies of Interpolating Actors: an actor that interpolates fixed action values, and a Q(s, a) critic."""

from typing import Any

import torch as th
from gymnasium import spaces
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor
from torch import nn

from sb3_contcontrol.common.policies import ActionValueCritic, Actor, ActorCriticPolicy

WEIGHT_FUNCTIONS = ("exp", "square")


def weight_function(y: th.Tensor, name: str) -> th.Tensor:
    """f(y): the positive function that turns the actor's outputs into unnormalised weights (e^y or y²)."""
    return th.exp(y) if name == "exp" else y * y


class InterpolatingActor(Actor):
    """A(s) = Σ_i o_i v_i for each action dimension, o_i = f(y_i) / Σ_j f(y_j) (thesis 3.4.3).

    The network ``mu`` outputs ``interpolation_points`` numbers y per action dimension; the fixed
    values v are spread evenly over the scaled action range [-1, 1], so A(s) always lies inside it.

    :param observation_space: the observation space
    :param action_space: the (Box) action space
    :param net_arch: hidden layer sizes
    :param features_extractor: the network that turns observations into features
    :param features_dim: number of features
    :param interpolation_points: n >= 2 fixed values per action dimension
    :param weight_function: f, ``"exp"`` (e^y) or ``"square"`` (y²)
    :param activation_fn: activation after each hidden layer
    :param normalize_images: whether to divide image observations by 255
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        net_arch: list[int],
        features_extractor: BaseFeaturesExtractor,
        features_dim: int,
        interpolation_points: int = 3,
        weight_function: str = "exp",
        activation_fn: type[nn.Module] = nn.Tanh,
        normalize_images: bool = True,
    ) -> None:
        self.interpolation_points = interpolation_points
        self.weight_function = weight_function
        super().__init__(
            observation_space,
            action_space,
            net_arch,
            features_extractor,
            features_dim,
            activation_fn=activation_fn,
            normalize_images=normalize_images,
        )
        self.action_dim = int(action_space.shape[0])
        self.register_buffer("action_values", th.linspace(-1.0, 1.0, interpolation_points))

    def _output_dim(self) -> int:
        return int(self.action_space.shape[0]) * self.interpolation_points

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        del data["output_activation"]
        data.update(interpolation_points=self.interpolation_points, weight_function=self.weight_function)
        return data

    def outputs(self, obs: th.Tensor) -> th.Tensor:
        """y, shape (batch, action_dim, interpolation_points)."""
        y = self.mu(self.extract_features(obs, self.features_extractor))
        return y.view(-1, self.action_dim, self.interpolation_points)

    def f(self, y: th.Tensor) -> th.Tensor:
        """f(y), elementwise."""
        return weight_function(y, self.weight_function)

    def interpolate(self, f_y: th.Tensor) -> th.Tensor:
        """A = Σ_i f(y_i) v_i / Σ_j f(y_j) per action dimension, shape (batch, action_dim)."""
        return (f_y * self.action_values).sum(dim=2) / f_y.sum(dim=2)

    def from_net_output(self, output: th.Tensor) -> th.Tensor:
        """A(s) from ``mu``'s output y: the interpolation of f(y)."""
        return self.interpolate(self.f(output.view(-1, self.action_dim, self.interpolation_points)))

    def forward(self, obs: th.Tensor) -> th.Tensor:
        # A convex combination of values in [-1, 1], so the greedy action needs no clipping.
        return self.interpolate(self.f(self.outputs(obs)))


class InterpolatingActorsPolicy(ActorCriticPolicy):
    """An interpolating actor and an action-value critic Q(s, a) (the critic of ADHDP).

    ``net_arch`` is a list for both networks or ``dict(pi=[...], qf=[...])``. With target
    networks, both the actor and the critic have a target copy. Takes the keywords of
    :class:`sb3_contcontrol.common.policies.ActorCriticPolicy` (except ``actor_output_activation``), and:

    :param interpolation_points: n >= 2 fixed action values per action dimension, spread evenly over [-1, 1]
    :param weight_function: f, ``"exp"`` (e^y) or ``"square"`` (y²)
    """

    actor_class = InterpolatingActor
    critic_class = ActionValueCritic
    critic_key = "qf"
    actor_has_target = True
    actor: InterpolatingActor

    def __init__(self, *args: Any, interpolation_points: int = 3, weight_function: str = "exp", **kwargs: Any) -> None:
        if (
            isinstance(interpolation_points, bool)
            or not isinstance(interpolation_points, int)
            or interpolation_points < 2
        ):
            raise ValueError(f"interpolation_points={interpolation_points!r} is out of range: expected an integer >= 2")
        if weight_function not in WEIGHT_FUNCTIONS:
            raise ValueError(f"weight_function={weight_function!r} is unknown: expected one of {WEIGHT_FUNCTIONS}")
        if kwargs.get("actor_output_activation") is not None:
            raise ValueError("actor_output_activation does not apply: the interpolation keeps actions in [-1, 1]")
        self.interpolation_points = interpolation_points
        self.weight_function = weight_function
        super().__init__(*args, **kwargs)

    def _actor_kwargs(self) -> dict[str, Any]:
        return {"interpolation_points": self.interpolation_points, "weight_function": self.weight_function}

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(interpolation_points=self.interpolation_points, weight_function=self.weight_function)
        return data


MlpPolicy = InterpolatingActorsPolicy
