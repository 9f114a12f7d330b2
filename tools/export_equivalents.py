#!/usr/bin/env python3
"""Export the corpus of equivalent exports: the reference network with its heads written
differently, built from the SAME seeded weights, so every export computes the same function.

Each entry writes DIR/NAME.onnx, NAME.input.npy and NAME.reference.npz (the PyTorch outputs of
the exported module) like tools/export_onnx.py. Before exporting, the script checks that the
variant's PyTorch outputs equal the reference model's (logits through a sigmoid for the variant
that leaves the sigmoid to the caller), so a corpus entry can only differ in how it is written.

Layouts (see LAYOUTS):
  level_join_after   translation: the levels of xy and of z are concatenated first and joined on
                     the last axis afterwards (not per level), xy cut into x and y by Slice
  nhwc_after_reshape every head splits its channels into (anchor, K) while NCHW and permutes
                     the 5-D view to NHWC; classification goes through a Gather on the class axis
  flatten_transpose  flatten(2) -> transpose(1, 2) -> reshape: a 3-D transpose after the
                     reshape; the classification sigmoid inside each level, after the transpose
  reordered_logits   the heads in another output order (hand first, features last and reversed),
                     rotation and translation cut from one joint pose tensor by Split and Slice,
                     and no classification sigmoid in the graph (the caller applies it)

  /usr/bin/python3 tools/export_equivalents.py [--out-dir build/models_equivalent] [--only NAME ...]
                                               [--jobs N] [--list]
"""
import argparse
import contextlib
import hashlib
import os
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tools.export_test_models import run_tasks  # noqa: E402

SUFFIXES = (".onnx", ".input.npy", ".reference.npz")
LAYOUTS = ("level_join_after", "nhwc_after_reshape", "flatten_transpose", "reordered_logits")
SWEEP_LAYOUT = "level_join_after"  # the failing export of the converter issue: every opset 9..17
# Export time hardly depends on the size (the graph does), and at 128 the seeded BN statistics
# of the 1x1 P7 map are so ill-conditioned that float32 rounding alone exceeds 1e-4 on feat5.
SIZE = 256


def corpus():
    """(layout, opset, size, keep_bn, fold, static_pads) for every entry, sized for CI.

    From opset 11 on every entry writes each pad as one constant Pad (static_pads, what an
    onnx-simplifier pass leaves): torch's own per-pad subgraphs triple the export time (83 s
    instead of 25 s of CPU at opset 13, and far more without constant folding), and
    tools/export_test_models.py already covers them at every opset. Without constant folding
    torch's shape arithmetic around the head reshapes stays in the graph for the converter.
    """
    entries = [(SWEEP_LAYOUT, op, SIZE, False, True, True) for op in range(9, 18)]
    entries += [(layout, op, SIZE, False, True, True) for layout in LAYOUTS[1:] for op in (9, 13)]
    entries += [(SWEEP_LAYOUT, 13, SIZE, False, False, True),  # torch's shape arithmetic left in
                ("reordered_logits", 11, SIZE, False, False, True),
                ("nhwc_after_reshape", 13, SIZE, True, True, True)]  # BatchNormalization kept
    return entries


def entry_name(layout, opset, size, keep_bn, fold, static_pads):
    return (f"equiv_{layout}_op{opset}_{size}" + ("_bn" if keep_bn else "") + ("" if fold else "_nofold") +
            ("_sp" if static_pads and opset >= 11 else ""))


# The code that shapes an export's bytes; a change to any of it re-exports the corpus.
def code_hash():
    h = hashlib.sha256()
    sources = sorted((ROOT / "tools" / "model").glob("*.py")) + [ROOT / "tools" / p for p in (
        "export_equivalents.py", "export_onnx.py", "onnx_static_pad.py")]
    for path in sources:
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


def build_module(layout, size):
    """The reference model with seeded weights, and the variant module wrapping it."""
    import torch
    from torch import nn

    from tools import export_onnx as ex
    from tools.model import OUTPUT_NAMES
    from tools.model.heads import NUM_ANCHORS

    reference = ex.build_model(None, 0, size)

    def trunks(head, features):
        return [head.trunk(feat, level) for level, feat in enumerate(features)]

    def nhwc_flat(x, k):
        """The original flatten: permute to NHWC, then view (N, H*W*A, K)."""
        return x.permute(0, 2, 3, 1).contiguous().view(x.shape[0], -1, k)

    def flat(x, k):
        n, c, h, w = x.shape
        if layout == "nhwc_after_reshape":  # split the channels while NCHW, permute the 5-D view
            return x.view(n, NUM_ANCHORS, k, h, w).permute(0, 3, 4, 1, 2).reshape(n, -1, k)
        if layout == "flatten_transpose":
            return x.flatten(2).transpose(1, 2).reshape(n, -1, k)
        return nhwc_flat(x, k)

    class Variant(nn.Module):
        def __init__(self):
            super().__init__()
            self.net = reference

        def forward(self, x):
            net = self.net
            features = net.bifpn(net.backbone_net(x))

            def simple(head, conv_name, k):
                return torch.cat([flat(getattr(head, conv_name)(t), k) for t in trunks(head, features)], dim=1)

            regression = simple(net.regressor, "header", 4)
            rotation = simple(net.rotation_net, "initial_rotation", 3)
            hand = simple(net.hand_net, "initial_hand_coords", 63)

            class_levels = [net.classifier.header(t) for t in trunks(net.classifier, features)]
            if layout == "flatten_transpose":  # the sigmoid per level, after the 3-D transpose
                parts = []
                for c in class_levels:
                    n = c.shape[0]
                    parts.append(c.flatten(2).transpose(1, 2).sigmoid().reshape(n, -1, 1))
                classification = torch.cat(parts, dim=1)
            elif layout == "nhwc_after_reshape":  # (N, A, 1, H, W)[:, :, 0] is a Gather
                parts = []
                for c in class_levels:
                    n, _, h, w = c.shape
                    parts.append(c.view(n, NUM_ANCHORS, 1, h, w)[:, :, 0].permute(0, 2, 3, 1).reshape(n, -1, 1))
                classification = torch.sigmoid(torch.cat(parts, dim=1))
            else:
                classification = torch.cat([flat(c, 1) for c in class_levels], dim=1)
                if layout != "reordered_logits":
                    classification = torch.sigmoid(classification)

            tnet = net.translation_net
            t_trunks = trunks(tnet, features)
            xy = [flat(tnet.initial_translation_xy(t), 2) for t in t_trunks]
            z = [flat(tnet.initial_translation_z(t), 1) for t in t_trunks]
            if layout == "level_join_after":
                xy_all = torch.cat(xy, dim=1)
                translation = torch.cat((xy_all[..., 0:1], xy_all[..., 1:2], torch.cat(z, dim=1)), dim=2)
            else:
                translation = torch.cat([torch.cat(p, dim=2) for p in zip(xy, z)], dim=1)

            if layout == "reordered_logits":
                pose = torch.cat((rotation, translation), dim=2)
                _, translation = torch.split(pose, [3, 3], dim=2)
                rotation = pose[:, :, 0:3]
                return (hand, translation, rotation, classification, regression) + tuple(reversed(features))
            return tuple(features) + (regression, classification, rotation, translation, hand)

    names = list(OUTPUT_NAMES)
    if layout == "reordered_logits":
        names = ["hand", "translation_raw", "rotation", "classification", "regression",
                 "feat5", "feat4", "feat3", "feat2", "feat1"]
    return reference, Variant().eval(), names


def check_equivalent(reference, variant, names, sample, layout):
    """The variant computes the reference's function (reordered_logits: before the sigmoid)."""
    import torch

    from tools import export_onnx as ex
    want = ex.reference_outputs(reference, sample)
    got = dict(zip(names, (t.numpy() for t in variant(sample))))
    if layout == "reordered_logits":
        got["classification"] = torch.sigmoid(torch.from_numpy(got["classification"])).numpy()
    for name, ref in want.items():
        if got[name].shape != ref.shape or abs(got[name] - ref).max() > 1e-5 * max(1.0, abs(ref).max()):
            raise AssertionError(f"{layout}: output {name} differs from the reference model")


def export_entry(task):
    """Exports one corpus entry (in a worker process); returns a line for the log."""
    import numpy as np
    import onnx
    import torch

    from tools import export_onnx as ex
    from tools.onnx_static_pad import static_pad_symbolic
    layout, opset, size, keep_bn, fold, static_pads, out_dir, stamp_value = task
    name = entry_name(layout, opset, size, keep_bn, fold, static_pads)
    out = Path(out_dir)
    t0 = time.perf_counter()
    torch.manual_seed(0)
    torch.set_num_threads(1)
    with torch.no_grad():
        reference, variant, names = build_module(layout, size)
        sample = ex.seeded_sample_input(size, 0)
        check_equivalent(reference, variant, names, sample, layout)
        outputs = {n: t.numpy().astype(np.float32) for n, t in zip(names, variant(sample))}
    np.save(out / f"{name}.input.npy", sample.numpy())
    np.savez(out / f"{name}.reference.npz", **outputs)
    training = torch.onnx.TrainingMode.PRESERVE if keep_bn else torch.onnx.TrainingMode.EVAL
    pads = static_pad_symbolic(opset) if static_pads else contextlib.nullcontext()
    with warnings.catch_warnings(), pads:
        warnings.simplefilter("ignore")  # tracer notes on SAME padding's static sizes, as in export_onnx
        torch.onnx.export(variant, sample, str(out / f"{name}.onnx"), opset_version=opset, training=training,
                          input_names=[ex.INPUT_NAME], output_names=names, do_constant_folding=fold)
    onnx.checker.check_model(str(out / f"{name}.onnx"))
    (out / f"{name}.stamp").write_text(stamp_value)
    return f"exported {name} in {time.perf_counter() - t0:.1f} s"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out-dir", type=Path, default=ROOT / "build" / "models_equivalent")
    parser.add_argument("--only", nargs="*", help="export only these entry names")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel exports (default: cores)")
    parser.add_argument("--list", action="store_true", help="print the entry names and exit")
    args = parser.parse_args(argv)
    entries = corpus()
    if args.list:
        for e in entries:
            print(entry_name(*e))
        return 0
    try:
        from tools import export_onnx  # noqa: F401
    except ImportError as error:
        print(f"export_equivalents: {error}; run tools/setup.sh and use /usr/bin/python3", file=sys.stderr)
        return 1
    args.out_dir.mkdir(parents=True, exist_ok=True)
    stamp_value = code_hash()
    started = time.perf_counter()
    todo = []
    for e in entries:
        name = entry_name(*e)
        if args.only and name not in args.only:
            continue
        stamp = args.out_dir / f"{name}.stamp"
        files = [args.out_dir / f"{name}{s}" for s in SUFFIXES]
        if not (all(f.exists() for f in files) and stamp.exists() and stamp.read_text() == stamp_value):
            todo.append(e + (str(args.out_dir), stamp_value))
    run_tasks(export_entry, todo, args.jobs)
    print(f"export_equivalents: {len(todo)} exported, {time.perf_counter() - started:.1f} s, in {args.out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
