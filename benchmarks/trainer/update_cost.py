"""Where an update's time goes on this CPU: one 256x256x256 product (fp32, bf16), and one gradient update.

The "FLOP-bound" figures of docs/training.md come from here. One torch thread unless --threads; random batches of 256,
the default 3 x 256 nets, FetchPush-sized inputs (25 observation + 3 goal dimensions, 4 action dimensions).

    python -m benchmarks.trainer.update_cost                 # products, then TD3 and SAC updates
    python -m benchmarks.trainer.update_cost --profile td3   # also the torch-profiler share of the products
"""

from __future__ import annotations

import argparse
import os
import time
from collections.abc import Callable

from benchmarks.trainer.speed import cpu_model

IN_DIM, ACTION_DIM, BATCH = 28, 4, 256  # FetchPush: 25 observation + 3 goal; 4 action dimensions


def per_call_ms(fn: Callable[[], object], n: int) -> float:
    """Mean milliseconds of ``fn()`` over ``n`` calls, after 20 warm-up calls."""
    for _ in range(20):
        fn()
    start = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - start) / n * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--algos", nargs="+", default=["td3", "sac"])
    parser.add_argument("--updates", type=int, default=200)
    parser.add_argument("--profile", nargs="*", default=[], help="algos to run under the torch profiler")
    args = parser.parse_args()
    import torch

    from zarm_envs.trainer import TrainConfig
    from zarm_envs.trainer.agents import make_agent

    torch.set_num_threads(args.threads)
    print(f"CPU {cpu_model()}; {args.threads} torch thread(s); load {os.getloadavg()}")
    a, b = torch.randn(256, 256), torch.randn(256, 256)
    for dtype in (torch.float32, torch.bfloat16):
        x, y = a.to(dtype), b.to(dtype)
        ms = per_call_ms(lambda x=x, y=y: x @ y, 2000)
        print(f"256x256x256 product, {str(dtype).removeprefix('torch.')}: {ms:.3f} ms, {2 * 256**3 / ms / 1e6:.1f} GFLOP/s")
    batch = (torch.randn(BATCH, IN_DIM), torch.rand(BATCH, ACTION_DIM) * 2 - 1, -torch.rand(BATCH),
             torch.randn(BATCH, IN_DIM), torch.ones(BATCH))
    for algo in args.algos:
        agent = make_agent(IN_DIM, ACTION_DIM, 1.0, TrainConfig(algo=algo, torch_threads=args.threads))
        ms = per_call_ms(lambda agent=agent: agent.update(*batch), args.updates)
        print(f"{algo} update (batch {BATCH}, default nets): {ms:.2f} ms")
        if algo in args.profile:
            from torch.profiler import ProfilerActivity, profile

            with profile(activities=[ProfilerActivity.CPU]) as prof:
                for _ in range(50):
                    agent.update(*batch)
            events = prof.key_averages()
            total = sum(e.self_cpu_time_total for e in events) / 50 / 1e3
            products = sum(e.self_cpu_time_total for e in events if e.key in ("aten::addmm", "aten::mm")) / 50 / 1e3
            print(f"  under the profiler: {total:.1f} ms per update, of which matrix products {products:.1f} ms")


if __name__ == "__main__":
    main()
