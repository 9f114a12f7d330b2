#!/usr/bin/env python3
"""Train HMD-EgoPose (tools/model) on the synthetic drill (tools/syndrill), on CPU.

  /usr/bin/python3 tools/train.py --out-dir DIR [--size 128] [--batch 16] [--budget-minutes 90]
                                  [--lr 5e-4] [--warmup 150] [--seed 1] [--resume]

Weights start from tools/model's seeded initialisation (no pretrained weights exist here), with
the RetinaNet prior on the classifier's bias (every anchor starts at score 0.01, so the focal
loss does not begin with thousands of confident false positives) and the regression heads'
last layers scaled down so the first poses are near the mean. Frames are rendered on the fly in
one loader worker (training split, --seed). Adam; the learning rate warms up linearly over
--warmup steps and then follows a cosine over the time budget down to lr/20, so a run stopped at
its budget has annealed whatever its step rate was. DIR/last.pth (model, optimiser, step,
elapsed time, loss history) is written every --checkpoint-minutes, on SIGTERM/SIGINT, when
DIR/STOP appears, and at the end; --resume continues from it. DIR/train_log.jsonl holds the
averaged losses every --log-every steps.
"""
import argparse
import json
import math
import os
import signal
import sys
import time
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import torch  # noqa: E402

from tools.model.checkpoint import load_checkpoint  # noqa: E402
from tools.model.hmd_egopose import HmdEgoPose  # noqa: E402
from tools.model.seeded_weights import apply_seeded_weights  # noqa: E402
from tools.syndrill import drill_mesh, losses  # noqa: E402
from tools.syndrill.training_data import SyntheticDrillFrames, worker_init  # noqa: E402

PRIOR_PROBABILITY = 0.01
HEAD_OUTPUT_GAIN = 0.1
MEAN_DEPTH_M = 0.6
LR_FLOOR = 0.05
# Measured here: with ~12 runnable processes on 2 cores, a batch-16 step took 5-8 s on one torch
# thread and 80 s on two (the OpenMP workers wait on each other while preempted). So the run uses
# --threads only while the 1-minute load average says the cores are free.
IDLE_LOAD = 3.0
THREAD_CHECK_STEPS = 20


def pick_threads(wanted, idle_load=IDLE_LOAD):
    return wanted if os.getloadavg()[0] < idle_load else 1


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out-dir", type=Path, required=True)
    p.add_argument("--size", type=int, default=128)
    p.add_argument("--batch", type=int, default=16)
    p.add_argument("--lr", type=float, default=5e-4)
    p.add_argument("--warmup", type=int, default=150)
    p.add_argument("--budget-minutes", type=float, default=90.0)
    p.add_argument("--max-steps", type=int, default=10 ** 9)
    p.add_argument("--seed", type=int, default=1, help="training-split data seed")
    p.add_argument("--init-seed", type=int, default=0, help="tools/model seeded initialisation")
    p.add_argument("--checkpoint-minutes", type=float, default=4.0)
    p.add_argument("--log-every", type=int, default=10)
    p.add_argument("--threads", type=int, default=2, help="torch threads when the machine is otherwise idle")
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--idle-load", type=float, default=IDLE_LOAD,
                   help="use --threads while the 1-minute load average is below this (the rest of the load niced, "
                        "a higher value lets training keep both cores)")
    p.add_argument("--rotation-weight", type=float, default=1.0, help="weight of the rotation loss")
    p.add_argument("--hand-weight", type=float, default=1.0, help="weight of the hand-joint loss")
    p.add_argument("--translation-weight", type=float, default=1.0, help="weight of the translation loss")
    p.add_argument("--init-checkpoint", type=Path,
                   help="start from these weights (e.g. tools/model/from_egp.py's rebuild of the shipped "
                        ".egp) instead of the seeded initialisation; ignored with --resume when DIR/last.pth exists")
    p.add_argument("--frozen-bn", action="store_true",
                   help="BatchNorm uses its running statistics (eval mode) while its scale and shift train: "
                        "fine-tuning at batch 16, where the 1x1 P7 level's batch statistics are noise")
    p.add_argument("--adapt-bn-frames", type=int, default=0,
                   help="before training, re-estimate every BatchNorm's running statistics on this many "
                        "training frames at --size, keeping its scale and shift (moving a 128 model to 256: "
                        "each level's statistics change with the input size)")
    p.add_argument("--resume", action="store_true")
    p.add_argument("--restart-schedule", action="store_true",
                   help="with --resume: a new warm-up and cosine over this run's --budget-minutes (a warm restart)")
    return p.parse_args(argv)


@torch.no_grad()
def initial_model(size, init_seed):
    model = HmdEgoPose()
    apply_seeded_weights(model, init_seed, size)
    last_layers = [model.regressor.header, model.rotation_net.initial_rotation,
                   model.translation_net.initial_translation_xy, model.translation_net.initial_translation_z,
                   model.hand_net.initial_hand_coords]
    for block in last_layers:
        block.pointwise_conv.conv.weight.mul_(HEAD_OUTPUT_GAIN)
        block.pointwise_conv.conv.bias.zero_()
    model.translation_net.initial_translation_z.pointwise_conv.conv.bias.fill_(MEAN_DEPTH_M)
    hand_bias = model.hand_net.initial_hand_coords.pointwise_conv.conv.bias.view(-1, 3)
    hand_bias[:, 2] = MEAN_DEPTH_M
    model.classifier.header.pointwise_conv.conv.bias.fill_(-math.log((1 - PRIOR_PROBABILITY) / PRIOR_PROBABILITY))
    return model


def learning_rate(args, step, elapsed_s):
    """Warm-up over --warmup steps, then a cosine over the budget; step and elapsed_s count from the
    schedule's start (the first run, or this one after --restart-schedule)."""
    warm = min(1.0, (step + 1) / max(1, args.warmup))
    progress = min(1.0, elapsed_s / (60.0 * args.budget_minutes))
    return args.lr * warm * (LR_FLOOR + (1 - LR_FLOOR) * 0.5 * (1 + math.cos(math.pi * progress)))


@torch.no_grad()
def adapt_batch_norm(model, data, frames, batch=16):
    """Running statistics of each BatchNorm from `frames` frames of `data` (a cumulative average);
    the affine parameters stay, so each layer's output keeps the distribution it was trained for."""
    norms = [m for m in model.modules() if isinstance(m, torch.nn.BatchNorm2d)]
    momenta = [m.momentum for m in norms]
    for m in norms:
        m.reset_running_stats()
        m.momentum = None
    model.train()
    for start in range(0, frames, batch):
        model(torch.stack([data[i]["image"] for i in range(start, min(frames, start + batch))]))
    for m, momentum in zip(norms, momenta):
        m.momentum = momentum


def save(path, model, optimizer, state):
    tmp = path.with_suffix(".tmp")
    torch.save({"model": model.state_dict(), "optimizer": optimizer.state_dict(), **state}, str(tmp))
    os.replace(tmp, path)


def main(argv=None):
    args = parse_args(argv)
    torch.set_num_threads(args.threads)
    torch.manual_seed(args.seed)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    checkpoint_path = args.out_dir / "last.pth"
    resuming = args.resume and checkpoint_path.exists()
    if resuming or args.init_checkpoint:
        model = HmdEgoPose()
        if not resuming:
            load_checkpoint(model, args.init_checkpoint)
            print(f"starting from {args.init_checkpoint}", flush=True)
    else:
        model = initial_model(args.size, args.init_seed)
    optimizer = torch.optim.Adam(model.parameters(), lr=args.lr)
    state = {"step": 0, "elapsed_s": 0.0, "history": [], "args": {k: str(v) for k, v in vars(args).items()},
             "runs": []}
    if resuming:
        saved = torch.load(str(checkpoint_path), map_location="cpu")
        model.load_state_dict(saved["model"])
        optimizer.load_state_dict(saved["optimizer"])
        state.update({k: saved[k] for k in ("step", "elapsed_s", "history") if k in saved})
        state["runs"] = saved.get("runs", [{"from_step": 0, "args": saved.get("args")}])
        print(f"resumed at step {state['step']} ({state['elapsed_s'] / 60:.1f} min trained)", flush=True)
    # Each (re)start with its arguments, so the provenance says what changed when.
    state["runs"].append({"from_step": state["step"], "args": state["args"]})
    losses.WEIGHTS.update(rotation=args.rotation_weight, hand=args.hand_weight,
                          translation=args.translation_weight)
    points = torch.tensor(drill_mesh.metric_points(), dtype=torch.float32)
    data = SyntheticDrillFrames(args.seed, args.size)
    if args.adapt_bn_frames and not resuming:
        # Frames of another data seed: none of them is a frame the run trains on.
        adapt_batch_norm(model, SyntheticDrillFrames(args.seed + 10 ** 6, args.size), args.adapt_bn_frames)
        print(f"BatchNorm statistics re-estimated on {args.adapt_bn_frames} frames at {args.size}", flush=True)
    model.classifier.emit_logits = True
    model.train()
    if args.frozen_bn:
        for m in model.modules():
            if isinstance(m, torch.nn.BatchNorm2d):
                m.eval()
    sampler = range(state["step"] * args.batch, 10 ** 9)
    loader = torch.utils.data.DataLoader(data, batch_size=args.batch, sampler=sampler, num_workers=args.workers,
                                         worker_init_fn=worker_init, prefetch_factor=4 if args.workers else 2,
                                         persistent_workers=args.workers > 0)
    stop = {"signal": False}
    for sig in (signal.SIGTERM, signal.SIGINT):
        signal.signal(sig, lambda *_: stop.update(signal=True))
    log = open(args.out_dir / "train_log.jsonl", "a")
    sums, count = {}, 0
    last_save = time.monotonic()
    started = time.monotonic() - state["elapsed_s"]
    window = time.monotonic()
    # Where the learning-rate schedule starts: the first run, or this run after --restart-schedule
    # (whose budget then counts this run's time only).
    schedule_step, schedule_s = (state["step"], state["elapsed_s"]) if args.restart_schedule else (0, 0.0)
    for batch in loader:
        if state["step"] % THREAD_CHECK_STEPS == 0 or state["step"] == state["runs"][-1]["from_step"]:
            torch.set_num_threads(pick_threads(args.threads, args.idle_load))
        elapsed = time.monotonic() - started
        lr = learning_rate(args, state["step"] - schedule_step, elapsed - schedule_s)
        for group in optimizer.param_groups:
            group["lr"] = lr
        parts = losses.pose_losses(model(batch["image"]), batch, points)
        optimizer.zero_grad()
        parts["total"].backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 10.0)
        optimizer.step()
        state["step"] += 1
        state["elapsed_s"] = time.monotonic() - started
        for k, v in parts.items():
            sums[k] = sums.get(k, 0.0) + float(v)
        count += 1
        if state["step"] % args.log_every == 0:
            entry = {"step": state["step"], "minutes": round(state["elapsed_s"] / 60, 2), "lr": lr,
                     "threads": torch.get_num_threads(),
                     "s_per_step": round((time.monotonic() - window) / count, 3),
                     **{k: round(v / count, 4) for k, v in sums.items()}}
            state["history"].append(entry)
            print(json.dumps(entry), flush=True)
            log.write(json.dumps(entry) + "\n")
            log.flush()
            sums, count, window = {}, 0, time.monotonic()
        done = (state["elapsed_s"] - schedule_s >= 60 * args.budget_minutes or state["step"] >= args.max_steps
                or stop["signal"] or (args.out_dir / "STOP").exists())
        if done or time.monotonic() - last_save >= 60 * args.checkpoint_minutes:
            save(checkpoint_path, model, optimizer, state)
            last_save = time.monotonic()
            print(f"checkpoint: step {state['step']} -> {checkpoint_path}", flush=True)
        if done:
            break
    return 0


if __name__ == "__main__":
    sys.exit(main())
