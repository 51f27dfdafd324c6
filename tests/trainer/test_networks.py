"""Networks: the in-place ReLUs give exactly the values and gradients of ordinary ones."""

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
