#!/usr/bin/env python3
"""Times dynoNet's own PyTorch layers on the long-record shapes of bench_nn_core, on this machine.

One training iteration (forward, backward, Adam step) in float32 on one sequence, as dynoNet trains:
  * WH   G(1 -> 8, n_b = n_a = 3, n_k = 1) -> F(8 -> 16 -> 8, tanh) -> G(8 -> 1, 3, 3), 65,000
         samples: bench_nn_core's BM_LongRecordWH<float>/0;
  * EMPS its examples/EMPS model, G(1 -> 10, 2, 2, n_k = 1) -> F(10 -> 20 -> 5) -> G(5 -> 1, 2, 2)
         -> cumsum * Ts, 24,841 samples: BM_EmpsDynonetIteration<float>.
dynoNet is imported from a checkout you give it (nothing of it is part of motiongen); needs PyTorch
(Debian: python3-torch) and SciPy. Prints the median wall and CPU time per iteration:

    python3 benchmarks/nn/time_dynonet.py --dynonet PATH/TO/dynonet --threads 1 --iterations 30
"""
import argparse
import os
import sys
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dynonet", required=True, help="path of a dynoNet checkout (torchid/ or src/dynonet/)")
    ap.add_argument("--threads", type=int, default=1, help="torch.set_num_threads (SciPy's lfilter is serial)")
    ap.add_argument("--iterations", type=int, default=30, help="timed iterations per model, after 3 warm-up ones")
    args = ap.parse_args()
    try:
        import numpy as np
        import torch
    except ImportError as e:
        sys.exit("time_dynonet.py: needs numpy and PyTorch (Debian: python3-torch): %s" % e)
    sys.path.insert(0, os.path.abspath(args.dynonet))
    sys.path.insert(1, os.path.join(os.path.abspath(args.dynonet), "src"))
    try:
        from torchid.module.lti import MimoLinearDynamicalOperator as G
        from torchid.module.static import MimoStaticNonLinearity as F
    except ImportError:
        try:
            from dynonet.lti import MimoLinearDynamicalOperator as G
            from dynonet.static import MimoStaticNonLinearity as F
        except ImportError as e:
            sys.exit("time_dynonet.py: no dynoNet modules under '%s': %s" % (args.dynonet, e))
    torch.set_num_threads(args.threads)
    torch.manual_seed(0)

    def run(name, blocks, model, steps):
        u, y = torch.randn(1, steps, 1), torch.randn(1, steps, 1)
        params = [p for b in blocks for p in b.parameters()]
        opt = torch.optim.Adam(params, lr=1e-4)
        wall, cpu = [], []
        for it in range(args.iterations + 3):
            t0, c0 = time.perf_counter(), time.process_time()
            opt.zero_grad()
            loss = torch.mean((model(u) - y) ** 2)
            loss.backward()
            opt.step()
            if it >= 3:
                wall.append(time.perf_counter() - t0)
                cpu.append(time.process_time() - c0)
        print("dynoNet %-5s %6d samples, %d thread(s): median %.2f ms wall, %.2f ms CPU per iteration (%d iterations)"
              % (name, steps, args.threads, 1e3 * np.median(wall), 1e3 * np.median(cpu), args.iterations), flush=True)

    g1, f1, g2 = G(1, 8, 3, 3, 1), F(8, 8, n_hidden=16, activation="tanh"), G(8, 1, 3, 3)
    run("WH", (g1, f1, g2), lambda u: g2(f1(g1(u))), 65000)
    e1, ef, e2 = G(1, 10, 2, 2, 1), F(10, 5, activation="tanh"), G(5, 1, 2, 2)
    run("EMPS", (e1, ef, e2), lambda u: torch.cumsum(e2(ef(e1(u))), dim=1) * 1e-3, 24841)


if __name__ == "__main__":
    main()
