#!/usr/bin/env python3
"""Rendered test-split frames as network inputs, for tests that run the runtime without Python.

  /usr/bin/python3 tools/syndrill/model_inputs.py --out DIR [--count 4] [--size 128] [--seed 7001]

Renders --count frames (make_dataset.py, test split, --seed) and writes DIR/NNNN.input.npy: each
frame resized to --size the way the runtime's pre-processing does (bilinear, half-pixel centres)
and ImageNet-normalised, float32 NHWC [1, size, size, 3] (Session::run's layout).
"""
import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import cv2
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
from tools.syndrill import targets  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", required=True)
    p.add_argument("--count", type=int, default=4)
    p.add_argument("--size", type=int, default=128)
    p.add_argument("--seed", type=int, default=7001)
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, str(ROOT / "tools/syndrill/make_dataset.py"), "--split", "test", "--count",
                        str(args.count), "--seed", str(args.seed), "--out", tmp], check=True, stdout=subprocess.DEVNULL)
        for i in range(args.count):
            image = cv2.imread(str(Path(tmp) / f"{i:04d}.png"))
            if image is None:
                sys.exit(f"model_inputs: make_dataset.py wrote no frame {i:04d}.png")
            nhwc = targets.network_input(cv2.cvtColor(image, cv2.COLOR_BGR2RGB), args.size).transpose(1, 2, 0)[None]
            np.save(out / f"{i:04d}.input.npy", np.ascontiguousarray(nhwc, dtype=np.float32))
    print(f"model_inputs: {args.count} inputs of {args.size}x{args.size} in {out}")


if __name__ == "__main__":
    main()
