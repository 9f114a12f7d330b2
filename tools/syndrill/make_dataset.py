#!/usr/bin/env python3
"""Write a split of the synthetic drill data set, or the moving demo sequence.

  /usr/bin/python3 tools/syndrill/make_dataset.py --split train|test --count N --seed S --out D
  /usr/bin/python3 tools/syndrill/make_dataset.py --split sequence --count N --seed S --out D [--raw]

Frames are D/NNNN.png (RGB; train/test 256x256 at fx = fy = 480, c = 128; the sequence 896x504 at
the HoloLens 2 PV camera) and D/labels.json: per frame `file`, `R` (3x3 row-major, model to
camera), `t` (metres), `box` (x1, y1, x2, y2 pixels), `hand` (21x3 metres, camera frame) and
`camera` (fx, fy, cx, cy), `full_box` (unclipped) and `visible_fraction` (of the full box inside
the image); train/test frames also carry `present` (false: no drill, and then no pose fields) and
`kind`. --raw also writes D/NNNN.rgb (the raw RGB bytes `egopose estimate --format rgb` reads) and
D/truth.txt (one line per frame with a drill: file, R (9), t (3), hand (63), box (4), visible
fraction (1)).
"""
import argparse
import json
import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent.parent))

import cv2  # noqa: E402

from tools.syndrill import scene, sequence  # noqa: E402


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--split", choices=sorted(scene.SPLITS), required=True)
    p.add_argument("--count", type=int, required=True)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--raw", action="store_true", help="also write NNNN.rgb and truth.txt")
    args = p.parse_args(argv)
    if args.count <= 0:
        p.error(f"--count must be positive, got {args.count}")
    return args


def truth_line(name, label):
    values = (label["R"] + label["t"] + [v for joint in label["hand"] for v in joint] + label["box"] +
              [label["visible_fraction"]])
    return name + " " + " ".join(f"{v:.9g}" for v in values)


def main(argv=None):
    args = parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    labels, truth = [], []
    for index in range(args.count):
        if args.split == "sequence":
            image, label = sequence.make_sequence_frame(args.seed, index, args.count)
        else:
            image, label = scene.make_frame(args.seed, args.split, index)
        name = f"{index:04d}.png"
        cv2.imwrite(str(args.out / name), cv2.cvtColor(image, cv2.COLOR_RGB2BGR))
        if args.raw:
            (args.out / f"{index:04d}.rgb").write_bytes(image.tobytes())
            if label.get("present", True):  # truth.txt lists the frames with a drill (the sequence: all)
                truth.append(truth_line(f"{index:04d}.rgb", label))
        labels.append({"file": name, **label})
    meta = {"split": args.split, "seed": args.seed, "count": args.count,
            "width": int(image.shape[1]), "height": int(image.shape[0]), "frames": labels}
    (args.out / "labels.json").write_text(json.dumps(meta, indent=1))
    if args.raw:
        (args.out / "truth.txt").write_text("\n".join(truth) + "\n")
    print(f"{args.out}: {args.count} {args.split} frames {image.shape[1]}x{image.shape[0]}, seed {args.seed}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
