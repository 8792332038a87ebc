"""Thesis mode's networks without autograd: the forward pass and its closed-form backward pass.

A thesis-mode update is one transition through networks of a few dozen units, where building
and walking autograd's graph costs more than the arithmetic. For a multilayer perceptron the
thesis writes the gradient out (backpropagation, chapter 2): with z = W x + b and h = g(z),

    ∂/∂W = δ xᵀ,  ∂/∂b = δ,  δ_x = Wᵀ δ,  δ_z = g'(z) ⊙ δ_h,  tanh' = 1 - h², relu' = [h > 0].

:class:`ClosedFormMLP` computes exactly that with the kernels autograd's own backward functions
call (``mm`` in the same layouts, ``tanh_backward``, ``threshold_backward``, ``sum``), so its
gradients equal ``torch.autograd.grad``'s bit for bit (tests/test_closed_form.py). It applies to
an ``nn.Sequential`` of ``nn.Linear``, ``nn.Tanh`` and ``nn.ReLU`` behind SB3's ``FlattenExtractor``
on a flat ``Box`` observation; :func:`closed_form` returns None for anything else, and the
methods then use autograd as before. Module hooks are not run on this path (see :func:`closed_form`).
"""

from typing import Any

import torch as th
from gymnasium import spaces
from stable_baselines3.common.torch_layers import FlattenExtractor
from torch import nn
from torch.nn import functional as F

_aten = th.ops.aten


class ClosedFormMLP:
    """Forward and backward of an MLP (``nn.Linear`` layers with ``nn.Tanh`` or ``nn.ReLU`` between).

    Call it under ``torch.no_grad()`` (the thesis-mode updates run under one): with grad mode on,
    the parameters' operations would also be recorded for autograd, for nothing.

    :param mlp: the network; its parameters are used in place (updates to them are seen here)
    """

    def __init__(self, mlp: nn.Sequential) -> None:
        self.layers: list[tuple[str, Any]] = []
        for module in mlp:
            if type(module) is nn.Linear:
                self.layers.append(("linear", (module.weight, module.bias)))
            elif type(module) is nn.Tanh:
                self.layers.append(("tanh", None))
            elif type(module) is nn.ReLU and not module.inplace:
                self.layers.append(("relu", None))
            else:
                raise TypeError(f"{type(module).__name__} has no closed form here")
        if not self.layers or any(kind == "linear" and params[1] is None for kind, params in self.layers):
            raise TypeError("every layer needs a bias")

    def forward(self, x: th.Tensor) -> tuple[th.Tensor, list[th.Tensor]]:
        """The output and what the backward pass needs: each layer's input (the last is the output)."""
        x = x.float()  # what SB3's preprocess_obs does to a Box observation
        cache = [x]
        for kind, params in self.layers:
            if kind == "linear":
                x = F.linear(x, *params)
            elif kind == "tanh":
                x = th.tanh(x)
            else:
                x = th.relu(x)
            cache.append(x)
        return x, cache

    def backward(
        self, cache: list[th.Tensor], grad: th.Tensor, input_grad: bool = False, params: bool = True
    ) -> tuple[list[th.Tensor], th.Tensor | None]:
        """Gradients of Σ grad ⊙ output: one per parameter (in ``parameters()`` order; none without
        ``params``) and, with ``input_grad``, the input's. Each step is the kernel of autograd's
        backward function: addmm's (``grad.t().mm(x)`` for W, ``grad.sum(0)`` for b, ``grad.mm(W)``
        for x), TanhBackward's ``tanh_backward(grad, h)`` and ReluBackward's ``threshold_backward(grad, h, 0)``."""
        grads: list[th.Tensor] = []
        for index in range(len(self.layers) - 1, -1, -1):
            kind, layer_params = self.layers[index]
            if kind == "linear":
                weight, _ = layer_params
                if params:
                    grads.append(grad.sum(0))
                    grads.append(grad.t().mm(cache[index]))
                if index > 0 or input_grad:
                    grad = grad.mm(weight)
            elif kind == "tanh":
                grad = _aten.tanh_backward(grad, cache[index + 1])
            else:
                grad = _aten.threshold_backward(grad, cache[index + 1], 0)
        grads.reverse()  # [W1, b1, W2, b2, ...] as parameters() gives them (b was appended first)
        return grads, grad if input_grad else None


def mse_loss_backward(scale: float, prediction: th.Tensor, target: th.Tensor) -> th.Tensor:
    """The gradient of ``scale * F.mse_loss(prediction, target)`` (mean reduction) with respect to
    ``prediction``: MulBackward's ``scale`` passed to MseLossBackward's kernel, as autograd computes it."""
    return _aten.mse_loss_backward(th.tensor(float(scale)), prediction, target, 1)  # 1: Reduction::Mean


def set_gradients(params: list[th.Tensor], grads: list[th.Tensor] | tuple[th.Tensor, ...]) -> None:
    """Store closed-form gradients where ``backward()`` would, for an optimizer's ``step()``."""
    for param, grad in zip(params, grads, strict=True):
        param.grad = grad


def _plain(model: nn.Module) -> bool:
    hooks = ("_forward_hooks", "_forward_pre_hooks", "_backward_hooks", "_backward_pre_hooks")
    return not any(getattr(module, name, None) for module in model.modules() for name in hooks)


def closed_form(model: nn.Module, net: nn.Sequential) -> ClosedFormMLP | None:
    """The closed form of ``model`` (an actor or critic whose network is ``net``) when it is a plain
    MLP behind a ``FlattenExtractor`` on a flat float ``Box`` observation and no module hooks are set
    (they would not run); None otherwise (the caller keeps autograd)."""
    observation_space = getattr(model, "observation_space", None)
    if not (
        isinstance(observation_space, spaces.Box)
        and len(observation_space.shape) == 1
        and type(getattr(model, "features_extractor", None)) is FlattenExtractor
        and _plain(model)
    ):
        return None
    try:
        return ClosedFormMLP(net)
    except TypeError:
        return None


class NetworkForm:
    """An actor's or a critic's forward and backward pass for thesis mode: the closed form of its
    MLP when :func:`closed_form` finds one, autograd through the module otherwise.

    ``forward(obs)`` (or ``forward(obs, actions)`` for a critic of Q(s, a), which concatenates the
    two) returns the output, detached, and a cache; ``backward(cache, grad)`` returns the
    gradients of Σ grad ⊙ output with respect to the network's parameters and, with
    ``action_grad``, to the actions given to ``forward``.

    :param model: the actor or critic module
    :param net: its MLP (``mu`` of an actor, ``value_net`` of a critic)
    """

    def __init__(self, model: nn.Module, net: nn.Sequential) -> None:
        self.model = model
        self.params = list(model.parameters())
        self.mlp = closed_form(model, net)
        self.action_dim = int(model.action_space.shape[0])

    def forward(self, obs: th.Tensor, actions: th.Tensor | None = None) -> tuple[th.Tensor, Any]:
        if self.mlp is not None:
            x = obs if actions is None else th.cat((obs.float(), actions), dim=1)
            output, cache = self.mlp.forward(x)
            return output, cache
        with th.enable_grad():  # the thesis-mode updates run under no_grad
            if actions is None:
                output = self.model(obs)
            else:
                actions = actions.detach().requires_grad_(True)
                output = self.model(obs, actions)
        return output.detach(), (output, actions)

    def backward(
        self, cache: Any, grad: th.Tensor, action_grad: bool = False, params: bool = True
    ) -> tuple[list[th.Tensor], th.Tensor | None]:
        if self.mlp is not None:
            grads, input_grad = self.mlp.backward(cache, grad, input_grad=action_grad, params=params)
            if input_grad is not None:  # CatBackward: the action's columns of the input's gradient
                input_grad = input_grad.narrow(1, input_grad.shape[1] - self.action_dim, self.action_dim)
            return grads, input_grad
        output, actions = cache
        inputs = (self.params if params else []) + ([actions] if action_grad else [])
        grads = list(th.autograd.grad(output, inputs, grad_outputs=grad))
        return (grads[:-1], grads[-1]) if action_grad else (grads, None)
