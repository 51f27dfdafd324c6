"""Networks: in-place ReLUs change nothing; under bf16 autocast the output layer still runs in fp32."""

import torch
from torch import nn

from zarm_envs.trainer.networks import mlp


def test_in_place_relu_mlp_matches_out_of_place_bit_for_bit():
    torch.manual_seed(0)
    fast = mlp(28, 4, (64, 64, 64))
    plain = mlp(28, 4, (64, 64, 64))
    plain.load_state_dict(fast.state_dict())
    for module in plain.modules():
        if isinstance(module, nn.ReLU):
            module.inplace = False
    assert any(isinstance(m, nn.ReLU) and m.inplace for m in fast.modules())
    x = torch.randn(256, 28)
    out_fast, out_plain = fast(x), plain(x)
    torch.testing.assert_close(out_fast, out_plain, rtol=0, atol=0)
    out_fast.square().mean().backward()
    out_plain.square().mean().backward()
    for a, b in zip(fast.parameters(), plain.parameters()):
        torch.testing.assert_close(a.grad, b.grad, rtol=0, atol=0)


def test_bf16_autocast_keeps_the_output_layer_and_gradients_in_fp32():
    torch.manual_seed(0)
    net = mlp(32, 1, (256, 256, 256))
    x = torch.randn(256, 32)
    reference = net(x)
    with torch.autocast("cpu", dtype=torch.bfloat16):
        hidden = nn.Sequential(*list(net)[:-1])(x)
        out = net(x)
    assert hidden.dtype == torch.bfloat16
    assert out.dtype == torch.float32
    # bfloat16 keeps 8 bits of mantissa: hidden-layer rounding moves the output by well under 1 % of its scale.
    assert (out - reference).abs().max() < 0.01 * reference.abs().max()
    out.square().mean().backward()
    assert all(p.grad is not None and p.grad.dtype == torch.float32 for p in net.parameters())



def test_sac_log_probability_is_the_density_of_the_scaled_squashed_action():
    from torch.distributions import AffineTransform, Normal, TanhTransform, TransformedDistribution

    from zarm_envs.trainer.networks import LOG_STD_MAX, LOG_STD_MIN, GaussianActor

    for max_action in (1.0, 2.5):
        torch.manual_seed(0)
        actor = GaussianActor(6, 3, (32,), max_action)
        x = torch.randn(64, 6)
        action, log_prob = actor(x)
        mean, log_std = actor.net(x).chunk(2, dim=-1)
        log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (torch.tanh(log_std) + 1)
        dist = TransformedDistribution(Normal(mean, log_std.exp()),
                                       [TanhTransform(), AffineTransform(0.0, max_action)])
        keep = (action.abs() < 0.99 * max_action).all(-1)  # atanh is ill-conditioned at the bounds
        assert keep.sum() > 32
        torch.testing.assert_close(log_prob[keep], dist.log_prob(action).sum(-1)[keep], rtol=1e-4, atol=1e-3)


def test_glorot_init_gives_zero_biases_and_glorot_bounds_and_torch_init_stays_the_default():
    torch.manual_seed(0)
    default = mlp(28, 4, (256, 256))
    torch.manual_seed(0)
    assert all(torch.equal(a, b) for a, b in zip(default.parameters(), mlp(28, 4, (256, 256), "torch").parameters()))
    glorot = mlp(28, 4, (256, 256), "glorot")
    for layer in (m for m in glorot.modules() if isinstance(m, nn.Linear)):
        fan_out, fan_in = layer.weight.shape
        bound = (6.0 / (fan_in + fan_out)) ** 0.5
        assert torch.count_nonzero(layer.bias) == 0
        assert layer.weight.abs().max() <= bound
        assert layer.weight.abs().max() > 0.95 * bound  # uniform over the whole range, not a narrower one
    hidden = next(m for m in default.modules() if isinstance(m, nn.Linear) and m.in_features == 256)
    assert hidden.weight.abs().max() <= 256**-0.5 and torch.count_nonzero(hidden.bias) > 0


def test_an_unknown_init_is_refused_by_name():
    import pytest

    from zarm_envs.trainer.config import TrainConfig
    from zarm_envs.trainer.errors import ConfigError

    with pytest.raises(ConfigError, match="unknown init 'xavier'"):
        TrainConfig(init="xavier").validate()
    with pytest.raises(ValueError, match="unknown init 'he'"):
        mlp(3, 1, (4,), "he")
