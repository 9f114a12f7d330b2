#!/usr/bin/env python3
"""Write the provenance JSON that sits beside a shipped model.

  /usr/bin/python3 tools/syndrill/provenance.py --checkpoint last.pth [--checkpoint more.pth ...]
      --eval-torch t.json --eval-egopose e.json [--precision fp16 --eval-egopose-fp32 e32.json]
      --test-seed S [--tuning tune.json --tuning-seed S2 --max-false-rate R]
      [--previous models/egopose_syndrill.json --note TEXT] --out models/egopose_syndrill.json

Beside the summaries it records how far the runtime's per-frame ADD is from PyTorch's on the
frames both detect (the .egp as shipped, and its fp32 conversion when given). Several
--checkpoint files are the stages of one training (e.g. 128 then 256), in order; --previous
keeps the record of the model this training started from (its own training and results), so
the chain of runs stays in one file; --tuning is the evaluation the score threshold was chosen
on (a split other than the test one).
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


def stage_record(path, saved):
    """One training stage (one checkpoint): its arguments, steps, time and losses."""
    history, train_args = saved.get("history", []), saved["args"]
    return {"checkpoint": path.name, "size": int(train_args["size"]), "data_seed": int(train_args["seed"]),
            "steps": saved["step"], "batch": int(train_args["batch"]),
            "frames_seen": saved["step"] * int(train_args["batch"]), "minutes": round(saved["elapsed_s"] / 60, 1),
            "optimizer": "Adam", "lr": float(train_args["lr"]), "warmup_steps": int(train_args["warmup"]),
            "schedule": f"linear warm-up, then cosine over {train_args['budget_minutes']} min to lr/20",
            "first_logged_losses": history[0] if history else None,
            "last_logged_losses": history[-1] if history else None,
            "loss_curve_every_100_steps": [h for h in history if h["step"] % 100 == 0],
            "runs": saved.get("runs", []),
            **({"weights_averaged_over_steps": saved["averaged_from"]} if "averaged_from" in saved else {})}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--checkpoint", type=Path, action="append", required=True)
    p.add_argument("--previous", type=Path, help="the provenance JSON of the model training started from")
    p.add_argument("--note", default="", help="what this training changed, in a sentence")
    p.add_argument("--tuning", type=Path, help="evaluation JSON of the split the threshold was chosen on")
    p.add_argument("--tuning-seed", type=int)
    p.add_argument("--max-false-rate", type=float, help="the false-detection rate the threshold was chosen for")
    p.add_argument("--rule", help="how the threshold was chosen, when not as the lowest with at most "
                                  "--max-false-rate false detections")
    p.add_argument("--eval-torch", type=Path, required=True)
    p.add_argument("--eval-egopose", type=Path, required=True, help="egopose on the shipped .egp")
    p.add_argument("--precision", choices=("fp32", "fp16"), default="fp32", help="the shipped .egp's weights")
    p.add_argument("--eval-egopose-fp32", type=Path, help="egopose on the same network converted at fp32")
    p.add_argument("--test-seed", type=int, required=True)
    p.add_argument("--out", type=Path, required=True)
    args = p.parse_args(argv)
    stages = [torch.load(str(path), map_location="cpu") for path in args.checkpoint]
    saved = stages[-1]
    torch_eval = json.loads(args.eval_torch.read_text())
    runtime_eval = json.loads(args.eval_egopose.read_text())
    train_args = saved["args"]
    record = {
        "model": "HMD-EgoPose (tools/model, iter 0), trained here on this project's synthetic drill data set "
                 "(tools/syndrill); not Colibri, not the original's weights",
        "input_size": int(train_args["size"]),
        "precision": args.precision,
        "score_threshold": runtime_eval.get("threshold"),
        "training": {
            "stages": [stage_record(path, stage) for path, stage in zip(args.checkpoint, stages)],
            "steps": sum(stage["step"] for stage in stages),
            "minutes": round(sum(stage["elapsed_s"] for stage in stages) / 60, 1),
            "note": args.note,
        },
        "data": {
            "camera": "rendered at 256x256, fx = fy = 480, cx = cy = 128; resized to the input size (area)",
            "kinds": scene.KIND_SHARES, "distractor_share_of_drill_frames": scene.DISTRACTOR_SHARE,
            "rotation_range_deg": {"yaw": scene.YAW_DEG, "pitch": scene.PITCH_DEG, "roll": scene.ROLL_DEG,
                                   "about": "camera y, x, z axes, from a side view (bit right, handle down)"},
            "depth_range_m": list(scene.DEPTH_RANGE),
            "centre_fraction_of_image": list(scene.CENTRE_FRACTION),
            "border_centre_fraction_of_image": list(scene.BORDER_FRACTION),
        },
        "test": {"split": "test", "seed": args.test_seed,
                 "pytorch": torch_eval["summary"], "pytorch_average_precision": torch_eval["precision_recall"][
                     "average_precision"],
                 "egopose": runtime_eval["summary"],
                 "egopose_against_pytorch": runtime_against_pytorch(torch_eval, runtime_eval)},
    }
    if args.tuning:
        tuning = json.loads(args.tuning.read_text())
        # What is chosen is what the model ships with (the runtime evaluation's threshold); a
        # tuning run that picked another one needs --rule to say why it was not taken.
        if args.rule is None and tuning["threshold"] != record["score_threshold"]:
            p.error(f"--tuning chose {tuning['threshold']} but the model ships at {record['score_threshold']} "
                    "(the --eval-egopose threshold): give --rule to say how it was chosen")
        record["threshold_choice"] = {
            "split": "test", "seed": args.tuning_seed,
            "rule": args.rule or f"the lowest threshold with at most {args.max_false_rate:.1%} false detections on "
                                 "no-drill frames",
            "chosen": record["score_threshold"],
            "average_precision": tuning["precision_recall"]["average_precision"],
            "curve": tuning["precision_recall"]["curve"][::max(1, len(tuning["precision_recall"]["curve"]) // 40)]}
    if args.previous:
        previous = json.loads(args.previous.read_text())
        # Its own record of what it continued from too, so the chain back to the seeded start stays.
        record["continued_from"] = {k: previous[k] for k in ("input_size", "precision", "score_threshold", "training",
                                                             "data", "test", "threshold_choice", "continued_from")
                                    if k in previous}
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
