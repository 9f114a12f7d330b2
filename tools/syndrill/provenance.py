#!/usr/bin/env python3
"""Write the provenance JSON that sits beside a shipped model.

  /usr/bin/python3 tools/syndrill/provenance.py --checkpoint last.pth --eval-torch t.json
      --eval-egopose e.json [--precision fp16 --eval-egopose-fp32 e32.json] --test-seed S
      --out models/egopose_syndrill.json

Beside the summaries it records how far the runtime's per-frame ADD is from PyTorch's on the
frames both detect (the .egp as shipped, and its fp32 conversion when given).
"""
import argparse
import json
import statistics
import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent.parent))

import torch  # noqa: E402

from tools.syndrill import scene  # noqa: E402


def runtime_against_pytorch(torch_eval, runtime_eval):
    """Per-frame |ADD| differences on the frames both detect, and the frames only one detects."""
    a, b = torch_eval["frames"], runtime_eval["frames"]
    both = [abs(x["add_mm"] - y["add_mm"]) for x, y in zip(a, b) if x["detected"] and y["detected"]]
    return {"frames_both_detect": len(both),
            "add_difference_mm_max": round(max(both), 4) if both else None,
            "add_difference_mm_median": round(statistics.median(both), 4) if both else None,
            "frames_over_0.1_mm": sum(1 for d in both if d > 0.1),
            "detection_disagreements": sum(1 for x, y in zip(a, b) if x["detected"] != y["detected"])}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--checkpoint", type=Path, required=True)
    p.add_argument("--eval-torch", type=Path, required=True)
    p.add_argument("--eval-egopose", type=Path, required=True, help="egopose on the shipped .egp")
    p.add_argument("--precision", choices=("fp32", "fp16"), default="fp32", help="the shipped .egp's weights")
    p.add_argument("--eval-egopose-fp32", type=Path, help="egopose on the same network converted at fp32")
    p.add_argument("--test-seed", type=int, required=True)
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args(argv)
    saved = torch.load(str(args.checkpoint), map_location="cpu")
    torch_eval = json.loads(args.eval_torch.read_text())
    runtime_eval = json.loads(args.eval_egopose.read_text())
    history = saved["history"]
    train_args = saved["args"]
    record = {
        "model": "HMD-EgoPose (tools/model, iter 0), trained here on this project's synthetic drill data set "
                 "(tools/syndrill); not Colibri, not the original's weights",
        "input_size": int(train_args["size"]),
        "precision": args.precision,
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
            "note": "rotation weight 3 from step 721, direct axis-angle term (weight 0.1) from step 838; "
                    "from step 1255 a second run (--restart-schedule: its own warm-up and cosine over its budget)",
        },
        "data": {
            "camera": "rendered at 256x256, fx = fy = 480, cx = cy = 128; resized to the input size (area)",
            "rotation_range_deg": {"yaw": scene.YAW_DEG, "pitch": scene.PITCH_DEG, "roll": scene.ROLL_DEG,
                                   "about": "camera y, x, z axes, from a side view (bit right, handle down)"},
            "depth_range_m": list(scene.DEPTH_RANGE),
            "centre_fraction_of_image": list(scene.CENTRE_FRACTION),
        },
        "test": {"split": "test", "seed": args.test_seed,
                 "pytorch": torch_eval["summary"],
                 "egopose": runtime_eval["summary"],
                 "egopose_against_pytorch": runtime_against_pytorch(torch_eval, runtime_eval)},
    }
    if args.eval_egopose_fp32:
        fp32_eval = json.loads(args.eval_egopose_fp32.read_text())
        record["test"]["egopose_fp32"] = fp32_eval["summary"]
        record["test"]["egopose_fp32_against_pytorch"] = runtime_against_pytorch(torch_eval, fp32_eval)
    # The training directory is machine-specific: written relative to the home directory.
    text = json.dumps(record, indent=1).replace(str(Path.home()), "~")
    args.out.write_text(text + "\n")
    print(args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
