#!/usr/bin/env python3
"""Export HMD-EgoPose to ONNX the way the original pipeline does (docs/network.md, "Outputs").

Writes DIR/BASE.onnx, DIR/BASE.input.npy (the (1,3,S,S) float32 sample input) and
DIR/BASE.reference.npz (PyTorch eval outputs for that input, keyed by output name,
uncompressed). Without --checkpoint the weights are deterministic seeded stand-ins.

Run with Debian's interpreter, e.g.
  /usr/bin/python3 tools/export_onnx.py --opset 13 --out-dir build/models
"""
import argparse
import contextlib
import sys
import time
import warnings
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make `tools` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tools.dependencies import require_modules  # noqa: E402

require_modules("numpy", "torch", "onnx")  # says what to install if one is missing

import numpy as np  # noqa: E402
import onnx  # noqa: E402
import torch  # noqa: E402

from tools.model import (OUTPUT_NAMES, SIZE_MULTIPLE, CheckpointError, HmdEgoPose,  # noqa: E402
                         count_trainable_parameters, load_checkpoint)
from tools.model.seeded_weights import apply_seeded_weights, seeded_sample_input  # noqa: E402
from tools.onnx_static_pad import static_pad_symbolic  # noqa: E402

INPUT_NAME = "input"
DEFAULT_OPSET = 9  # what hmdegopose/misc_utils.py export_to_onnx uses
SUPPORTED_OPSETS = range(9, 18)  # torch 1.13 exports up to 17
DEFAULT_SIZE = 256


def default_name(opset, size, keep_bn):
    return f"egopose_op{opset}_{size}" + ("_bn" if keep_bn else "")


def parse_args(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--checkpoint", type=Path,
                        help="trained state_dict (.pth); default: seeded stand-in weights")
    parser.add_argument("--opset", type=int, default=DEFAULT_OPSET, choices=SUPPORTED_OPSETS,
                        metavar="{9..17}", help=f"ONNX opset (default {DEFAULT_OPSET})")
    parser.add_argument("--size", type=int, default=DEFAULT_SIZE,
                        help=f"input height = width, a multiple of {SIZE_MULTIPLE} (default {DEFAULT_SIZE})")
    parser.add_argument("--static-pads", action="store_true",
                        help="at opset >= 11, write each pad as one constant Pad node (smaller, faster "
                             "export; not what plain torch writes)")
    parser.add_argument("--keep-bn", action="store_true",
                        help="keep BatchNormalization nodes instead of folding them into the convs")
    parser.add_argument("--seed", type=int, default=0,
                        help="seed for the stand-in weights and the sample input (default 0)")
    parser.add_argument("--out-dir", type=Path, default=Path("."), help="output directory (default: .)")
    parser.add_argument("--name", help="base file name (default e.g. egopose_op9_256, egopose_op13_256_bn)")
    args = parser.parse_args(argv)
    if args.size <= 0 or args.size % SIZE_MULTIPLE != 0:
        parser.error(f"--size must be a positive multiple of {SIZE_MULTIPLE} (the P7 stride; "
                     f"otherwise the BiFPN up/down-sampled maps do not line up), got {args.size}")
    if args.seed < 0:
        parser.error(f"--seed must be >= 0, got {args.seed}")
    return args


def build_model(checkpoint, seed, size):
    model = HmdEgoPose()
    if checkpoint is None:
        apply_seeded_weights(model, seed, size)
    else:
        load_checkpoint(model, checkpoint)
    return model.eval()


@torch.no_grad()
def reference_outputs(model, sample):
    features, *heads = model(sample)
    tensors = list(features) + heads
    return {name: t.numpy().astype(np.float32) for name, t in zip(OUTPUT_NAMES, tensors)}


def export(model, sample, path, opset, keep_bn, static_pads=False):
    # PRESERVE on an eval-mode model keeps inference-mode BatchNormalization nodes;
    # EVAL (the default, as in the original export) folds every BN into its conv.
    training = torch.onnx.TrainingMode.PRESERVE if keep_bn else torch.onnx.TrainingMode.EVAL
    # By default the graph is what plain torch 1.13 writes (at opset >= 11 each pad is a small
    # int64 subgraph): that is what users' own exports look like, so the converter must take it.
    pads = static_pad_symbolic(opset) if static_pads else contextlib.nullcontext()
    with warnings.catch_warnings(), pads:
        # Expected and harmless: SAME padding reads the traced size as Python ints (static
        # shapes are the intent); opset < 11 Upsample/Resize is exact for nearest x2; the static
        # pad constants carry no shape-inference entry but have a fixed shape.
        warnings.simplefilter("ignore", torch.jit.TracerWarning)
        warnings.filterwarnings("ignore", message=".*onnx:(Upsample|Resize) for ONNX opset")
        warnings.filterwarnings("ignore", message=".*shape inference of prim::Constant")
        # PRESERVE + folding only matters for a model in training mode; ours is in eval.
        warnings.filterwarnings("ignore", message=".*do_constant_folding=False")
        torch.onnx.export(model, sample, str(path), opset_version=opset, training=training,
                          input_names=[INPUT_NAME], output_names=list(OUTPUT_NAMES),
                          do_constant_folding=True)
    onnx.checker.check_model(str(path))


def main(argv=None):
    args = parse_args(argv)
    started = time.perf_counter()
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)  # bit-identical weights/reference on every run
    try:
        model = build_model(args.checkpoint, args.seed, args.size)
    except CheckpointError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    sample = seeded_sample_input(args.size, args.seed)

    base = args.name or default_name(args.opset, args.size, args.keep_bn)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    onnx_path = args.out_dir / f"{base}.onnx"
    np.save(args.out_dir / f"{base}.input.npy", sample.numpy())
    np.savez(args.out_dir / f"{base}.reference.npz", **reference_outputs(model, sample))
    export(model, sample, onnx_path, args.opset, args.keep_bn, args.static_pads)

    seconds = time.perf_counter() - started
    megabytes = onnx_path.stat().st_size / 1e6
    print(f"{onnx_path}: opset {args.opset}, input 1x3x{args.size}x{args.size}, "
          f"BN {'kept' if args.keep_bn else 'folded'}, "
          f"{count_trainable_parameters(model):,} trainable parameters, "
          f"{megabytes:.1f} MB, {seconds:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
