#!/usr/bin/env python3
"""Check an export against its reference: run BASE.onnx on BASE.input.npy with a small
torch-backed ONNX interpreter and compare with BASE.reference.npz.

onnxruntime is not available here; this interpreter covers exactly the operators the
HMD-EgoPose exports use (opsets 9..17, BN folded or kept), which makes it a check of the
exported graph (BN folding, pad amounts, resize, flattening) independent of PyTorch's
module code. Usage:  /usr/bin/python3 tools/verify_onnx.py DIR/egopose_op9_256
"""
import argparse
import sys
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make `tools` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tools.dependencies import require_modules  # noqa: E402

require_modules("numpy", "torch", "onnx")  # says what to install if one is missing

import numpy as np  # noqa: E402
import onnx  # noqa: E402
import torch  # noqa: E402
import torch.nn.functional as F  # noqa: E402
from onnx import helper, numpy_helper  # noqa: E402

RELATIVE_TOLERANCE = 1e-3  # of max(1, largest |reference|): float32 reordering and BN-folding noise


def _attrs(node):
    return {a.name: helper.get_attribute_value(a) for a in node.attribute}


def _torch_pads(onnx_pads):
    """ONNX [b0, b1, ..., e0, e1, ...] -> F.pad [b_last, e_last, ..., b0, e0]."""
    half = len(onnx_pads) // 2
    pairs = [(int(onnx_pads[i]), int(onnx_pads[i + half])) for i in reversed(range(half))]
    return [v for pair in pairs for v in pair]


def _conv(x, w, b=None, *, group=1, strides=(1, 1), pads=(0, 0, 0, 0), dilations=(1, 1), **_):
    x = F.pad(x, _torch_pads(pads))
    return F.conv2d(x, w, b, stride=tuple(strides), dilation=tuple(dilations), groups=group)


def _pad(x, pads, value=None, *, mode=b"constant"):
    # Attributes (opset < 11) and inputs (opset >= 11) bind to the same parameters.
    assert mode in (b"constant", "constant"), mode
    pads = pads.tolist() if torch.is_tensor(pads) else pads
    return F.pad(x, _torch_pads(pads), value=0.0 if value is None else float(value))


def _max_pool(x, *, kernel_shape, strides=None, pads=(0, 0, 0, 0), ceil_mode=0, **_):
    x = F.pad(x, _torch_pads(pads), value=-float("inf"))  # ONNX MaxPool pads ignore padded cells
    return F.max_pool2d(x, tuple(kernel_shape), tuple(strides or kernel_shape), ceil_mode=bool(ceil_mode))


def _reshape(x, shape, **_):
    shape = [x.shape[i] if v == 0 else int(v) for i, v in enumerate(shape.tolist())]
    return x.reshape(shape)


def _reduce_sum(x, axes, *, keepdims=1):
    # `axes` is an attribute before opset 13 and an input from 13 on.
    axes = tuple(int(a) for a in (axes.tolist() if torch.is_tensor(axes) else axes))
    return x.sum(dim=axes, keepdim=bool(keepdims))


def _nearest_resize(x, *rest, **attrs):
    mode = attrs.get("mode", b"nearest")
    assert mode in (b"nearest", "nearest"), mode
    scales = rest[0] if len(rest) == 1 else (rest[1] if len(rest) > 1 else None)  # Upsample | Resize
    if scales is not None and scales.numel():
        size = [int(round(s * f)) for s, f in zip(x.shape[2:], scales.tolist()[2:])]
    else:
        size = [int(v) for v in rest[2].tolist()[2:]]
    return F.interpolate(x, size=size, mode="nearest")


def _batch_norm(x, scale, bias, mean, var, *, epsilon=1e-5, **_):
    return F.batch_norm(x, mean, var, scale, bias, training=False, eps=epsilon)


OPS = {
    "Conv": _conv,
    "Pad": _pad,
    "MaxPool": _max_pool,
    "Reshape": _reshape,
    "ReduceSum": _reduce_sum,
    "Upsample": _nearest_resize,
    "Resize": _nearest_resize,
    "BatchNormalization": _batch_norm,
    "Add": lambda a, b: a + b,
    "Mul": lambda a, b: a * b,
    "Div": lambda a, b: a / b,
    "Sigmoid": lambda x: torch.sigmoid(x),
    "Relu": lambda x: torch.relu(x),
    "Identity": lambda x: x,
    "GlobalAveragePool": lambda x: x.mean(dim=(2, 3), keepdim=True),
    "Transpose": lambda x, *, perm: x.permute(*perm),
    "Concat": lambda *xs, axis: torch.cat(xs, dim=axis),
    "Gather": lambda x, i, *, axis=0: torch.index_select(x, axis, i.reshape(-1)).reshape(
        x.shape[:axis] + i.shape + x.shape[axis + 1:]),
}


@torch.no_grad()
def run_graph(model, feeds):
    """Evaluate `model` (onnx.ModelProto) on {input name: ndarray}; returns {output: ndarray}."""
    graph = model.graph
    values = {t.name: torch.from_numpy(numpy_helper.to_array(t).copy()) for t in graph.initializer}
    values.update({name: torch.from_numpy(np.asarray(a)) for name, a in feeds.items()})
    for node in graph.node:
        attrs = _attrs(node)
        if node.op_type == "Constant":
            values[node.output[0]] = torch.from_numpy(numpy_helper.to_array(attrs["value"]).copy())
            continue
        if node.op_type not in OPS:
            raise NotImplementedError(f"operator {node.op_type} is not covered by {Path(__file__).name}")
        args = [values[name] if name else None for name in node.input]
        while args and args[-1] is None:
            args.pop()
        values[node.output[0]] = OPS[node.op_type](*args, **attrs)
    return {o.name: values[o.name].numpy() for o in graph.output}


def compare_with_reference(base):
    """Rows (name, max |onnx - reference|, max |reference|, ok) for the export at `base`."""
    base = str(base)
    model = onnx.load(base + ".onnx")
    feeds = {model.graph.input[0].name: np.load(base + ".input.npy")}
    outputs = run_graph(model, feeds)
    reference = np.load(base + ".reference.npz")
    rows = []
    for name in reference.files:
        error = float(np.max(np.abs(outputs[name] - reference[name])))
        scale = float(np.max(np.abs(reference[name])))
        ok = outputs[name].shape == reference[name].shape and error <= RELATIVE_TOLERANCE * max(scale, 1.0)
        rows.append((name, error, scale, ok))
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description="Compare an ONNX export with its reference outputs.")
    parser.add_argument("base", help="path without extension, e.g. out/egopose_op9_256")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    rows = compare_with_reference(args.base)
    for name, error, scale, ok in rows:
        print(f"{name:16s} max abs err {error:.3e}  (max |ref| {scale:.3e})  {'ok' if ok else 'MISMATCH'}")
    return 0 if all(ok for *_, ok in rows) else 1


if __name__ == "__main__":
    sys.exit(main())
