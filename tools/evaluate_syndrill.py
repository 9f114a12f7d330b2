#!/usr/bin/env python3
"""Accuracy on a synthetic drill split (tools/syndrill/make_dataset.py), as the paper measures it.

  /usr/bin/python3 tools/evaluate_syndrill.py --data D --checkpoint model.pth [--size 128] [--out r.json]
  /usr/bin/python3 tools/evaluate_syndrill.py --data D --egp model.egp --egopose build/release/egopose

--checkpoint runs the PyTorch model (tools/model) and decodes as the runtime does; --egp runs
`egopose estimate --json` on every frame (raw RGB, with the training camera as a 4-value camera
file, so the engine's focal-matched crop is the whole 256 frame). Either way the predictions are
scored by tools/syndrill/metrics.py against D/labels.json only: detection rate (IoU >= 0.5), and
over the detections ADD, rotation, translation and hand errors (mean and median).
"""
import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import cv2  # noqa: E402
import numpy as np  # noqa: E402

from tools.syndrill import metrics  # noqa: E402


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--data", type=Path, required=True)
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--checkpoint", type=Path)
    source.add_argument("--egp", type=Path)
    p.add_argument("--egopose", type=Path, default=Path("build/release/egopose"))
    p.add_argument("--size", type=int, default=128, help="network input size (PyTorch path)")
    p.add_argument("--limit", type=int, default=0, help="score only the first N frames")
    p.add_argument("--out", type=Path, help="write predictions, per-frame errors and the summary as JSON")
    return p.parse_args(argv)


def read_rgb(path):
    return cv2.cvtColor(cv2.imread(str(path), cv2.IMREAD_COLOR), cv2.COLOR_BGR2RGB)


def predict_torch(args, frames):
    import torch
    from tools.model.checkpoint import load_checkpoint
    from tools.model.hmd_egopose import HmdEgoPose
    from tools.syndrill import decode, targets
    torch.set_num_threads(1)
    model = load_checkpoint(HmdEgoPose(), args.checkpoint).eval()
    anchor_set = targets.AnchorSet(args.size)
    out = []
    for frame in frames:
        image = read_rgb(args.data / frame["file"])
        scale = args.size / image.shape[1]
        with torch.no_grad():
            _, *heads = model(torch.from_numpy(targets.network_input(image, args.size))[None])
        out.append(decode.decode_best([h[0].numpy() for h in heads], anchor_set, frame["camera"], scale))
    return out


def predict_egopose(args, frames):
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for frame in frames:
            image = read_rgb(args.data / frame["file"])
            raw, cam = Path(tmp) / "frame.rgb", Path(tmp) / "camera.txt"
            raw.write_bytes(np.ascontiguousarray(image).tobytes())
            c = frame["camera"]
            cam.write_text(f"{c['fx']} {c['fy']} {c['cx']} {c['cy']}\n")
            cmd = [str(args.egopose), "estimate", str(args.egp), "--frame", str(raw), "--format", "rgb",
                   "--width", str(image.shape[1]), "--height", str(image.shape[0]), "--camera", str(cam), "--json"]
            result = subprocess.run(cmd, capture_output=True, text=True)
            if result.returncode != 0:
                raise SystemExit(f"egopose estimate failed on {frame['file']}: {result.stderr.strip()}")
            out.append(json.loads(result.stdout))
    return out


def format_summary(name, s):
    def cell(key):
        v = s[key]
        return "n/a" if v["mean"] is None else f"{v['mean']:.1f} / {v['median']:.1f}"
    return (f"{name}: {s['frames']} frames, detection {100 * s['detection_rate']:.1f} % ({s['detected']}); "
            f"mean / median over detections: ADD {cell('add_mm')} mm, rotation {cell('rotation_deg')} deg, "
            f"translation {cell('translation_mm')} mm, hand {cell('hand_mm')} mm")


def main(argv=None):
    args = parse_args(argv)
    labels = json.loads((args.data / "labels.json").read_text())
    frames = labels["frames"][:args.limit] if args.limit else labels["frames"]
    predictions = predict_torch(args, frames) if args.checkpoint else predict_egopose(args, frames)
    scored = [metrics.score_frame(p, f) for p, f in zip(predictions, frames)]
    summary = metrics.summarise(scored)
    name = f"PyTorch {args.checkpoint}" if args.checkpoint else f"egopose {args.egp}"
    print(format_summary(name, summary))
    if args.out:
        args.out.write_text(json.dumps({"source": name, "summary": summary, "frames": scored,
                                        "predictions": predictions}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
