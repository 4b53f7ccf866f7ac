#!/usr/bin/env python3
"""Writes dynoNet's own initial point of its EMPS model as a motiongen parameter file.

dynoNet's examples/EMPS/EMPS_train.py seeds numpy and torch, then builds
G1 = MimoLinearDynamicalOperator(1, 10, n_b=2, n_a=2, n_k=1), F1 = MimoStaticNonLinearity(10, 5),
G2 = MimoLinearDynamicalOperator(5, 1, n_b=2, n_a=2). This script does the same with dynoNet's own
classes, imported from a checkout you give it (nothing of dynoNet is part of motiongen), and writes
the 385 initial parameters in motiongen's Network::params() order, which

    sysid_benchmarks --datasets emps --emps-model dynonet --float true --iters 50000 \\
        --init-params FILE

then trains from. Needs PyTorch (Debian: python3-torch) and a dynoNet checkout:

    python3 examples/nn/export_dynonet_init.py --dynonet PATH/TO/dynonet --seed 0 --out dynonet_seed0.csv

Layout (what sysid_benchmarks' init_network reads): a CSV with one column `value`; per LTI block
b[o][i][k] then a[o][i][j] (dynoNet's b_coeff and a_coeff, flattened in their (out, in, k) order);
per Linear block the weight column-major (out x in), then the bias.
"""
import argparse
import os
import sys


def import_dynonet(path):
    sys.path.insert(0, os.path.abspath(path))
    try:  # the layout of the EMPS example's commits
        from torchid.module.lti import MimoLinearDynamicalOperator
        from torchid.module.static import MimoStaticNonLinearity
    except ImportError:
        sys.path.insert(0, os.path.join(os.path.abspath(path), "src"))
        from dynonet.lti import MimoLinearDynamicalOperator  # the later pip package's layout
        from dynonet.static import MimoStaticNonLinearity
    return MimoLinearDynamicalOperator, MimoStaticNonLinearity


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dynonet", required=True, help="path of a dynoNet checkout (torchid/ or src/dynonet/)")
    ap.add_argument("--seed", type=int, default=0, help="the seed EMPS_train.py passes to numpy and torch (it uses 0)")
    ap.add_argument("--out", required=True, help="parameter file to write")
    args = ap.parse_args()
    try:
        import numpy as np
        import torch
    except ImportError as e:
        sys.exit("export_dynonet_init.py: needs numpy and PyTorch (Debian: python3-torch): %s" % e)
    try:
        G, F = import_dynonet(args.dynonet)
    except ImportError as e:
        sys.exit("export_dynonet_init.py: no dynoNet modules under '%s': %s" % (args.dynonet, e))

    np.random.seed(args.seed)  # the order of EMPS_train.py's draws
    torch.manual_seed(args.seed)
    g1 = G(1, 10, n_b=2, n_a=2, n_k=1)
    f1 = F(10, 5, activation="tanh")
    g2 = G(5, 1, n_b=2, n_a=2, n_k=0)

    def lti(m):
        return list(m.b_coeff.detach().numpy().ravel()) + list(m.a_coeff.detach().numpy().ravel())

    def linear(layer):
        return list(layer.weight.detach().numpy().T.ravel()) + list(layer.bias.detach().numpy().ravel())

    values = lti(g1) + linear(f1.net[0]) + linear(f1.net[2]) + lti(g2)
    if len(values) != 385:
        sys.exit("export_dynonet_init.py: expected 385 parameters (dynoNet's EMPS model), got %d" % len(values))
    with open(args.out, "w") as f:
        f.write("value\n")
        for v in values:
            f.write("%.9g\n" % v)
    print("wrote %s: %d parameters of dynoNet's EMPS model, seed %d" % (args.out, len(values), args.seed))


if __name__ == "__main__":
    main()
