#!/usr/bin/env python3
"""Write the provenance JSON that sits beside a shipped model.

  /usr/bin/python3 tools/syndrill/provenance.py --checkpoint last.pth --eval-torch t.json
      --eval-egopose e.json --test-seed S --out models/egopose_syndrill.json
"""
import argparse
import json
import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent.parent))

import torch  # noqa: E402

from tools.syndrill import scene  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--eval-torch", type=Path, required=True)
    p.add_argument("--eval-egopose", type=Path, required=True)
    p.add_argument("--test-seed", type=int, required=True)
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args(argv)
    saved = torch.load(str(args.checkpoint), map_location="cpu")
    history = saved["history"]
    train_args = saved["args"]
    record = {
        "model": "HMD-EgoPose (tools/model, iter 0), trained here on this project's synthetic drill data set "
                 "(tools/syndrill); not Colibri, not the original's weights",
        "input_size": int(train_args["size"]),
        "precision": "fp32",
        "training": {
            "data_seed": int(train_args["seed"]), "init_seed": int(train_args["init_seed"]),
            "steps": saved["step"], "batch": int(train_args["batch"]), "frames_seen": saved["step"] * int(train_args["batch"]),
            "minutes": round(saved["elapsed_s"] / 60, 1), "optimizer": "Adam",
            "lr": float(train_args["lr"]), "warmup_steps": int(train_args["warmup"]),
            "schedule": f"linear warm-up, then cosine over {train_args['budget_minutes']} min to lr/20",
            "first_logged_losses": history[0] if history else None,
            "last_logged_losses": history[-1] if history else None,
            "loss_curve_every_100_steps": [h for h in history if h["step"] % 100 == 0],
            "runs": saved.get("runs", []),
            "note": "rotation weight 3 from step 721, direct axis-angle term (weight 0.1) from step 838",
        },
        "data": {
            "camera": "rendered at 256x256, fx = fy = 480, cx = cy = 128; resized to the input size (area)",
            "rotation_range_deg": {"yaw": scene.YAW_DEG, "pitch": scene.PITCH_DEG, "roll": scene.ROLL_DEG,
                                   "about": "camera y, x, z axes, from a side view (bit right, handle down)"},
            "depth_range_m": list(scene.DEPTH_RANGE),
            "centre_fraction_of_image": list(scene.CENTRE_FRACTION),
        },
        "test": {"split": "test", "seed": args.test_seed,
                 "pytorch": json.loads(args.eval_torch.read_text())["summary"],
                 "egopose": json.loads(args.eval_egopose.read_text())["summary"]},
    }
    args.out.write_text(json.dumps(record, indent=1) + "\n")
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
