#!/usr/bin/python3
"""PyTorch eager peer for bench/peers/run_peers.py: the reference network from tools/model/.

  /usr/bin/python3 bench/peers/torch_bench.py --input X.npy [--threads N] [--warmup W]
                   [--runs R] [--output-dir D] [--serve]

The weights are the seeded stand-ins that tools/export_test_models.py exported (seed 0, BN
statistics calibrated at the input's size), so the outputs match the models' .reference.npz.
Same command protocol as ort_bench.js: without --serve, time R runs and print one JSON line;
with --serve, answer "run K", "save D" and "quit" on stdin with one JSON line each.
"""
import argparse
import json
import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
import torch  # noqa: E402

from tools import export_onnx  # noqa: E402
from tools.model import OUTPUT_NAMES  # noqa: E402


class Peer:
    def __init__(self, input_path, threads, warmup):
        torch.set_num_interop_threads(1)
        t0 = time.perf_counter()
        x = np.load(input_path)
        # Built exactly as the exporter builds it: one thread makes the BN calibration bit-identical.
        torch.manual_seed(0)
        torch.set_num_threads(1)
        self.model = export_onnx.build_model(None, 0, x.shape[-1])
        torch.set_num_threads(threads)
        self.load_ms = (time.perf_counter() - t0) * 1e3
        self.x = torch.from_numpy(x)
        t1 = time.perf_counter()
        for _ in range(warmup):
            self.forward()
        self.warmup_ms = (time.perf_counter() - t1) * 1e3

    @torch.inference_mode()
    def forward(self):
        features, *heads = self.model(self.x)
        return list(features) + heads

    def time_runs(self, count):
        times = []
        for _ in range(count):
            t = time.perf_counter()
            self.forward()
            times.append((time.perf_counter() - t) * 1e3)
        return times

    def save(self, directory):
        directory = Path(directory)
        directory.mkdir(parents=True, exist_ok=True)
        for name, tensor in zip(OUTPUT_NAMES, self.forward()):
            np.save(directory / f"{name}.npy", tensor.numpy().astype(np.float32))
        return list(OUTPUT_NAMES)


def peak_rss_bytes():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # ru_maxrss is KiB on Linux


def serve(peer):
    def say(obj):
        print(json.dumps(obj), flush=True)

    say({"ready": True, "load_ms": peer.load_ms, "warmup_ms": peer.warmup_ms, "version": torch.__version__})
    for line in sys.stdin:
        cmd, _, arg = line.strip().partition(" ")
        try:
            if cmd == "run":
                say({"times_ms": peer.time_runs(int(arg))})
            elif cmd == "save":
                say({"saved": peer.save(arg)})
            elif cmd == "quit":
                say({"peak_rss_bytes": peak_rss_bytes()})
                break
            else:
                say({"error": f"unknown command '{cmd}'"})
        except Exception as error:  # report to the driver instead of dying mid-benchmark
            say({"error": f"{type(error).__name__}: {error}"})


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--input", required=True, type=Path)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--warmup", type=int, default=3)
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--output-dir", type=Path)
    parser.add_argument("--serve", action="store_true")
    args = parser.parse_args(argv)
    peer = Peer(args.input, args.threads, args.warmup)
    if args.serve:
        serve(peer)
        return 0
    times = sorted(peer.time_runs(args.runs))
    if args.output_dir:
        peer.save(args.output_dir)
    print(json.dumps({"threads": args.threads, "runs": args.runs, "load_ms": peer.load_ms,
                      "median_ms": float(np.median(times)), "min_ms": times[0],
                      "peak_rss_bytes": peak_rss_bytes()}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
