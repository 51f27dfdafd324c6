"""A seeded random critic batch shared by the tests that compare TD targets of one agent update."""

import torch

IN_DIM, ACTION_DIM = 7, 2


def random_update_batch(n: int = 64) -> tuple[torch.Tensor, ...]:
    """(x, action, reward, next_x, weight) for ``agent.update``: rewards in {-1, 0}, unit IS weights, seed 0."""
    torch.manual_seed(0)
    x, next_x = torch.randn(n, IN_DIM), torch.randn(n, IN_DIM)
    action, reward = torch.rand(n, ACTION_DIM) * 2 - 1, -torch.randint(0, 2, (n,)).float()
    return x, action, reward, next_x, torch.ones(n)
