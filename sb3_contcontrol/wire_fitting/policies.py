"""Policies of Wire Fitting: a network from s to n wires (actions and values) and their interpolation."""

from collections.abc import Callable
from typing import Any

import torch as th
from gymnasium import spaces
from stable_baselines3.common.policies import BaseModel
from stable_baselines3.common.torch_layers import BaseFeaturesExtractor, FlattenExtractor, create_mlp
from stable_baselines3.common.type_aliases import PyTorchObs, Schedule
from torch import nn

from sb3_contcontrol.common.closed_form import ClosedFormMLP, closed_form
from sb3_contcontrol.common.policies import DEFAULT_NET_ARCH, MLP, ThesisPolicy, hidden_sizes


def wire_interpolation(
    wire_actions: th.Tensor,
    wire_values: th.Tensor,
    actions: th.Tensor,
    smoothing: float,
    interpolation_eps: float,
    relative_smoothing: bool = False,
) -> th.Tensor:
    """Baird and Klopf's interpolation of the wires (thesis 3.4.1), one Q-value per row.

        d_i(s, a) = ‖a − a_i(s)‖² + c (q_max(s) − q_i(s)) + ε
        Q(s, a)   = Σ_i q_i(s) / d_i(s, a)  /  Σ_i 1 / d_i(s, a)

    q_max is held constant under differentiation, as in the thesis's partial derivatives of Q with
    respect to a_j and q_j; the value of Q is the same either way. With ``relative_smoothing`` the
    value term is measured in units of the wires' spread, c (q_max − q_i) / (q_max − q_min + ε)
    (the spread held constant too), so that c means the same whatever the scale of the values.

    :param wire_actions: a_i(s), shape (batch, n_wires, action_dim)
    :param wire_values: q_i(s), shape (batch, n_wires)
    :param actions: the actions a to evaluate, shape (batch, action_dim)
    :param smoothing: the smoothing factor c >= 0
    :param interpolation_eps: ε > 0, which keeps the distances away from zero
    :param relative_smoothing: divide the value term by the spread of the wire values
    :return: Q(s, a), shape (batch, 1)
    """
    q_max = wire_values.detach().max(dim=1, keepdim=True).values
    value_gaps = q_max - wire_values
    if relative_smoothing:
        spread = q_max - wire_values.detach().min(dim=1, keepdim=True).values
        value_gaps = value_gaps / (spread + interpolation_eps)
    distances = ((actions.unsqueeze(1) - wire_actions) ** 2).sum(dim=2) + smoothing * value_gaps
    inverse_distances = 1.0 / (distances + interpolation_eps)
    weighted_sum = (wire_values * inverse_distances).sum(dim=1, keepdim=True)
    return weighted_sum / inverse_distances.sum(dim=1, keepdim=True)


def wire_interpolation_backward(
    wire_actions: th.Tensor,
    wire_values: th.Tensor,
    actions: th.Tensor,
    smoothing: float,
    interpolation_eps: float,
    relative_smoothing: bool,
    grad: th.Tensor,
) -> tuple[th.Tensor, th.Tensor]:
    """The gradients of Σ grad ⊙ :func:`wire_interpolation` with respect to the wires' actions and
    values, in closed form (thesis 3.4.1). With w_i = 1 / (d_i + ε), W = Σ_i w_i and
    Q = Σ_i w_i q_i / W (q_max held constant):

        ∂Q/∂q_j = w_j / W + c w_j² (q_j - Q) / W
        ∂Q/∂a_j = 2 w_j² (q_j - Q) (a - a_j) / W

    (with ``relative_smoothing``, c is divided by the spread). Returns (∂/∂a_i, ∂/∂q_i).
    See :func:`wire_interpolation_and_backward`, which also returns Q.
    """
    _, backward = wire_interpolation_and_backward(
        wire_actions, wire_values, actions, smoothing, interpolation_eps, relative_smoothing
    )
    return backward(grad)


def wire_interpolation_and_backward(
    wire_actions: th.Tensor,
    wire_values: th.Tensor,
    actions: th.Tensor,
    smoothing: float,
    interpolation_eps: float,
    relative_smoothing: bool,
) -> tuple[th.Tensor, Callable[[th.Tensor], tuple[th.Tensor, th.Tensor]]]:
    """Q(s, a) as :func:`wire_interpolation` computes it, and the function from a gradient of Q to
    those of the wires' actions and values (:func:`wire_interpolation_backward`). Each step uses
    the kernel of autograd's backward function, so both equal autograd's bit for bit."""
    q_max = wire_values.max(dim=1, keepdim=True).values
    value_gaps = q_max - wire_values
    scale = None
    if relative_smoothing:
        scale = (q_max - wire_values.min(dim=1, keepdim=True).values) + interpolation_eps
        value_gaps = value_gaps / scale
    difference = actions.unsqueeze(1) - wire_actions
    distances = (difference**2).sum(dim=2) + smoothing * value_gaps
    reciprocal = (distances + interpolation_eps).reciprocal()
    inverse_distances = reciprocal * 1.0  # 1.0 / (d + ε), as Python's 1.0 / tensor computes it
    weighted_sum = (wire_values * inverse_distances).sum(dim=1, keepdim=True)
    total_weight = inverse_distances.sum(dim=1, keepdim=True)
    q_value = weighted_sum / total_weight

    def backward(grad: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        # Q = weighted_sum / total_weight (DivBackward), both sums (SumBackward: expand)
        grad_weighted = (grad / total_weight).expand_as(wire_values)
        grad_total = (-grad * ((weighted_sum / total_weight) / total_weight)).expand_as(wire_values)
        grad_inverse = grad_weighted * wire_values + grad_total
        # 1 / (d + ε): ReciprocalBackward -g w², after the product with 1.0
        grad_distances = -(grad_inverse * 1.0) * (reciprocal * reciprocal)
        grad_gaps = grad_distances * smoothing
        if scale is not None:
            grad_gaps = grad_gaps / scale
        grad_values = grad_weighted * inverse_distances + (-grad_gaps)
        # ‖a - a_i‖²: PowBackward g · 2 (a - a_i), then the subtraction's -1
        grad_actions = -(grad_distances.unsqueeze(2).expand_as(difference) * (2.0 * difference.pow(1.0)))
        return grad_actions, grad_values

    return q_value, backward


class WireNetwork(BaseModel):
    """The function approximator of Wire Fitting: s to n wires, each an action a_i(s) in [-1, 1]^d
    (a tanh output) and its value q_i(s).

    :param observation_space: the observation space
    :param action_space: the (Box) action space
    :param net_arch: hidden layer sizes (of each network when they are not shared)
    :param features_extractor: the network that turns observations into features
    :param features_dim: number of features
    :param n_wires: the number of wires n >= 1
    :param share_network: one network outputs all actions and values, or the actions and the values
        have a network each
    :param smoothing: the smoothing factor c >= 0 of the interpolation
    :param interpolation_eps: ε > 0 of the interpolation
    :param relative_smoothing: measure the value term in units of the wires' spread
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
        n_wires: int,
        share_network: bool,
        smoothing: float,
        interpolation_eps: float,
        activation_fn: type[nn.Module] = nn.Tanh,
        normalize_images: bool = True,
        relative_smoothing: bool = False,
    ) -> None:
        super().__init__(
            observation_space, action_space, features_extractor=features_extractor, normalize_images=normalize_images
        )
        self.n_wires = n_wires
        self.action_dim = int(action_space.shape[0])
        self.smoothing = smoothing
        self.interpolation_eps = interpolation_eps
        self.relative_smoothing = relative_smoothing
        self.share_network = share_network
        if share_network:
            self.wire_net = MLP(*create_mlp(features_dim, n_wires * (self.action_dim + 1), net_arch, activation_fn))
        else:
            self.action_net = MLP(*create_mlp(features_dim, n_wires * self.action_dim, net_arch, activation_fn))
            self.value_net = MLP(*create_mlp(features_dim, n_wires, net_arch, activation_fn))

    def forward(self, obs: th.Tensor) -> tuple[th.Tensor, th.Tensor]:
        """The wires of each state: actions (batch, n_wires, action_dim) and values (batch, n_wires)."""
        features = self.extract_features(obs, self.features_extractor)
        if self.share_network:
            outputs = self.wire_net(features)
            raw_actions, values = outputs[:, : -self.n_wires], outputs[:, -self.n_wires :]
        else:
            raw_actions, values = self.action_net(features), self.value_net(features)
        return th.tanh(raw_actions).view(-1, self.n_wires, self.action_dim), values

    def closed_forms(self) -> list[ClosedFormMLP] | None:
        """The closed forms of the network(s) (``common/closed_form.py``), None when there are none."""
        nets = [self.wire_net] if self.share_network else [self.action_net, self.value_net]
        forms = [closed_form(self, net) for net in nets]
        return None if any(form is None for form in forms) else forms  # type: ignore[return-value]

    def closed_form_wires(self, forms: list[ClosedFormMLP], obs: th.Tensor) -> tuple[th.Tensor, th.Tensor, Any]:
        """:meth:`forward` through the closed forms: wire actions, wire values and the backward's cache."""
        outputs = [form.forward(obs) for form in forms]
        if self.share_network:
            ((output, _),) = outputs
            raw_actions, values = output[:, : -self.n_wires], output[:, -self.n_wires :]
        else:
            raw_actions, values = outputs[0][0], outputs[1][0]
        squashed = th.tanh(raw_actions)
        return squashed.view(-1, self.n_wires, self.action_dim), values, (outputs, squashed)

    def closed_form_backward(
        self, forms: list[ClosedFormMLP], cache: Any, grad_actions: th.Tensor, grad_values: th.Tensor
    ) -> list[th.Tensor]:
        """The parameters' gradients from those of the wire actions and values (the rows of ``forward``)."""
        outputs, squashed = cache
        grad_raw = th.ops.aten.tanh_backward(grad_actions.reshape(squashed.shape), squashed)
        if self.share_network:
            (form,), ((_, form_cache),) = forms, outputs
            return form.backward(form_cache, th.cat((grad_raw, grad_values), dim=1))[0]
        action_grads = forms[0].backward(outputs[0][1], grad_raw)[0]
        return action_grads + forms[1].backward(outputs[1][1], grad_values)[0]

    def interpolate(self, wire_actions: th.Tensor, wire_values: th.Tensor, actions: th.Tensor) -> th.Tensor:
        """Q(s, a) from the wires of s, with this network's c and ε (see :func:`wire_interpolation`)."""
        return wire_interpolation(
            wire_actions, wire_values, actions, self.smoothing, self.interpolation_eps, self.relative_smoothing
        )

    def q_value(self, obs: th.Tensor, actions: th.Tensor) -> th.Tensor:
        """Q(s, a), shape (batch, 1)."""
        return self.interpolate(*self(obs), actions)

    def greedy_action(self, obs: th.Tensor) -> th.Tensor:
        """The action of the best wire, a_k(s) with k = argmax_i q_i(s): the interpolation's maximum."""
        wire_actions, wire_values = self(obs)
        best = wire_values.argmax(dim=1)
        return wire_actions[th.arange(wire_actions.shape[0], device=wire_actions.device), best]


class WireFittingPolicy(ThesisPolicy):
    """The wire network, its optimizer and, with ``use_target_networks``, a target copy.

    The greedy action is the best wire's action: no search over actions.

    :param observation_space: the observation space
    :param action_space: the (Box) action space
    :param lr_schedule: learning-rate schedule of the optimizer (the algorithm sets its rate)
    :param net_arch: hidden layer sizes
    :param n_wires: the number of wires n >= 1
    :param share_network: one network for the wires' actions and values (True) or one each (False)
    :param smoothing: the smoothing factor c >= 0 (about 0.01 in the thesis; its exact value matters little)
    :param interpolation_eps: ε > 0 of the interpolation
    :param relative_smoothing: measure the value term in units of the wires' spread
    :param activation_fn: activation after each hidden layer
    :param use_target_networks: keep a Polyak-averaged target copy for bootstrapping
    :param features_extractor_class: features extractor to use
    :param features_extractor_kwargs: keyword arguments for the features extractor
    :param normalize_images: whether to divide image observations by 255
    :param optimizer_class: the optimizer of replay mode (thesis mode uses plain SGD)
    :param optimizer_kwargs: keyword arguments for the optimizer
    """

    def __init__(
        self,
        observation_space: spaces.Space,
        action_space: spaces.Box,
        lr_schedule: Schedule,
        net_arch: list[int] | None = None,
        n_wires: int = 9,
        share_network: bool = True,
        smoothing: float = 0.01,
        interpolation_eps: float = 1e-6,
        relative_smoothing: bool = False,
        activation_fn: type[nn.Module] = nn.Tanh,
        use_target_networks: bool = False,
        features_extractor_class: type[BaseFeaturesExtractor] = FlattenExtractor,
        features_extractor_kwargs: dict[str, Any] | None = None,
        normalize_images: bool = True,
        optimizer_class: type[th.optim.Optimizer] = th.optim.Adam,
        optimizer_kwargs: dict[str, Any] | None = None,
    ) -> None:
        if isinstance(n_wires, bool) or not isinstance(n_wires, int) or n_wires < 1:
            raise ValueError(f"n_wires={n_wires!r} is out of range: expected an integer >= 1")
        if not (isinstance(smoothing, (int, float)) and 0 <= smoothing < float("inf")):
            raise ValueError(f"smoothing={smoothing!r} is out of range: expected a number >= 0")
        if not (isinstance(interpolation_eps, (int, float)) and 0 < interpolation_eps < float("inf")):
            raise ValueError(f"interpolation_eps={interpolation_eps!r} is out of range: expected a number > 0")
        net_arch = list(DEFAULT_NET_ARCH) if net_arch is None else hidden_sizes(net_arch)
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
        self.n_wires = n_wires
        self.share_network = share_network
        self.smoothing = float(smoothing)
        self.interpolation_eps = float(interpolation_eps)
        self.relative_smoothing = bool(relative_smoothing)
        self.q_net = self._make_wire_network()
        self.q_net.optimizer = self.optimizer_class(self.q_net.parameters(), lr=lr_schedule(1), **self.optimizer_kwargs)  # type: ignore[call-arg]
        self.q_net_target: WireNetwork | None = None
        if use_target_networks:
            self.q_net_target = self._make_wire_network()
            self.q_net_target.load_state_dict(self.q_net.state_dict())
            self.q_net_target.set_training_mode(False)

    def _make_wire_network(self) -> WireNetwork:
        features_extractor = self.make_features_extractor()
        return WireNetwork(
            self.observation_space,
            self.action_space,
            net_arch=self.net_arch,
            features_extractor=features_extractor,
            features_dim=features_extractor.features_dim,
            n_wires=self.n_wires,
            share_network=self.share_network,
            smoothing=self.smoothing,
            interpolation_eps=self.interpolation_eps,
            activation_fn=self.activation_fn,
            normalize_images=self.normalize_images,
            relative_smoothing=self.relative_smoothing,
        ).to(self.device)

    def _get_constructor_parameters(self) -> dict[str, Any]:
        data = super()._get_constructor_parameters()
        data.update(
            net_arch=self.net_arch,
            n_wires=self.n_wires,
            share_network=self.share_network,
            smoothing=self.smoothing,
            interpolation_eps=self.interpolation_eps,
            relative_smoothing=self.relative_smoothing,
        )
        return data

    def _predict(self, observation: PyTorchObs, deterministic: bool = False) -> th.Tensor:
        return self.q_net.greedy_action(observation)


MlpPolicy = WireFittingPolicy
