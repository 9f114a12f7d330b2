#!/usr/bin/env python3
"""Average the weights of several checkpoints of one training run (stochastic weight averaging).

  /usr/bin/python3 tools/average_checkpoints.py A.pth B.pth C.pth --out averaged.pth

Late in a run the weights wander around a minimum with the learning rate's noise; their mean
usually sits nearer it than any single one. This is only sound when the checkpoints share their
BatchNorm statistics, i.e. a `train.py --frozen-bn` run: there the running statistics do not
change, and the script refuses checkpoints whose statistics differ. The output keeps the last
checkpoint's training record (arguments, steps, losses, runs), which `provenance.py` reads, and
adds `averaged_from`: the step of each input.
"""
import argparse
import sys
from pathlib import Path

import torch

BN_STATISTICS = ("running_mean", "running_var", "num_batches_tracked")


def is_statistic(key):
    return key.rsplit(".", 1)[-1] in BN_STATISTICS


def average(states):
    """The element-wise mean of the trainable tensors; the BN statistics, which must be equal,
    from the first state."""
    first = states[0]
    for index, state in enumerate(states[1:], start=1):
        if state.keys() != first.keys():
            raise SystemExit(f"checkpoint {index} has other tensors than checkpoint 0")
        for key in first:
            if is_statistic(key) and not torch.equal(state[key], first[key]):
                raise SystemExit(f"checkpoint {index}: BatchNorm statistic {key} differs from checkpoint 0 "
                                 "(only --frozen-bn runs can be averaged)")
    return {key: (value.clone() if is_statistic(key) or not value.is_floating_point()
                  else torch.stack([state[key] for state in states]).mean(0))
            for key, value in first.items()}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("checkpoints", type=Path, nargs="+", help="train.py checkpoints of one run, oldest first")
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args(argv)
    if len(args.checkpoints) < 2:
        p.error("give at least two checkpoints")
    saved = [torch.load(str(path), map_location="cpu") for path in args.checkpoints]
    for path, one in zip(args.checkpoints, saved):
        if not isinstance(one, dict) or "model" not in one or "step" not in one:
            raise SystemExit(f"{path}: not a train.py checkpoint (no 'model' and 'step')")
    record = {key: value for key, value in saved[-1].items() if key not in ("model", "optimizer")}
    record["model"] = average([one["model"] for one in saved])
    record["averaged_from"] = [int(one["step"]) for one in saved]
    torch.save(record, str(args.out))
    print(f"averaged {len(saved)} checkpoints (steps {record['averaged_from']}) -> {args.out}")


if __name__ == "__main__":
    sys.exit(main())
