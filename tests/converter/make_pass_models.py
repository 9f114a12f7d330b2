#!/usr/bin/env python3
"""Tiny ONNX models for the converter's pass tests, exported by torch 1.13 at opsets 9 and 13.

Each model isolates one pattern of the real network (F.pad SAME padding, zero-padded max-pool,
BiFPN fusion with upsample or pool, SE block, BN kept, a two-level head) and is exported with
torch's own symbolics, so at opset 13 every F.pad drags along the in-graph pads subgraph the
converter has to fold. For NAME it writes NAME.onnx, NAME.input.npy and NAME.reference.npz
(PyTorch outputs keyed by output name). It also writes the models the rejection tests use, and
two hand-built ones the runtime's loader must stop the converter from writing.

  /usr/bin/python3 tests/converter/make_pass_models.py OUT_DIR
"""
import sys
import warnings
from pathlib import Path

import numpy as np
import onnx
import torch
import torch.nn.functional as F
from torch import nn

OPSETS = (9, 13)
SIZE = 128  # the converter only takes multiples of the network's P7 stride


def same_pad(x, kernel, stride):
    """TF SAME padding with zeros, as the network's Conv2dStaticSamePadding does it."""
    def amounts(size):
        total = max((-(-size // stride) - 1) * stride - size + kernel, 0)
        return total // 2, total - total // 2
    top, bottom = amounts(int(x.shape[-2]))
    left, right = amounts(int(x.shape[-1]))
    return F.pad(x, [left, right, top, bottom])


class SameConv(nn.Module):
    def __init__(self, cin, cout, kernel, stride=1, groups=1, bias=True):
        super().__init__()
        self.conv = nn.Conv2d(cin, cout, kernel, stride=stride, groups=groups, bias=bias)
        self.kernel, self.stride = kernel, stride

    def forward(self, x):
        return self.conv(same_pad(x, self.kernel, self.stride))


def swish(x):
    return x * torch.sigmoid(x)


def fusion_weights(values):
    w = torch.relu(values)
    return w / (torch.sum(w, dim=0) + 1e-4)


class ConvSwish(nn.Module):
    """3x3 s1, 3x3 s2 (0,1 | 0,1 pads), depthwise 5x5 and a 1x1 with a no-op F.pad."""

    def __init__(self):
        super().__init__()
        self.a = SameConv(3, 8, 3)
        self.b = SameConv(8, 16, 3, stride=2)
        self.dw = SameConv(16, 16, 5, groups=16, bias=False)
        self.pw = SameConv(16, 8, 1)

    def forward(self, x):
        x = swish(self.a(x))
        x = swish(self.b(x))
        x = swish(self.dw(x))
        return self.pw(x)


class ZeroPadMaxPool(nn.Module):
    """F.pad + MaxPool (zero padding) next to a MaxPool with its own (-inf) padding."""

    def __init__(self):
        super().__init__()
        self.conv = SameConv(3, 8, 1)
        with torch.no_grad():
            self.conv.conv.bias.fill_(-2.0)  # mostly negative outputs, so the pad value shows
        self.pool = nn.MaxPool2d(3, 2)
        self.own_pad_pool = nn.MaxPool2d(3, 2, padding=1)

    def forward(self, x):
        y = self.conv(x)
        return self.pool(same_pad(y, 3, 2)), self.own_pad_pool(y)


class FusionUpsample(nn.Module):
    """swish(w0 * a + w1 * up(b)) -> separable conv; w has a negative entry for relu to clamp."""

    def __init__(self):
        super().__init__()
        self.stem = SameConv(3, 8, 3, stride=2)
        self.down = SameConv(8, 8, 3, stride=2)
        self.w = nn.Parameter(torch.tensor([0.7, -0.3]))
        self.up = nn.Upsample(scale_factor=2, mode="nearest")
        self.dw = SameConv(8, 8, 3, groups=8, bias=False)
        self.pw = SameConv(8, 8, 1)

    def forward(self, x):
        a = self.stem(x)
        b = self.down(a)
        w = fusion_weights(self.w)
        return self.pw(self.dw(swish(w[0] * a + w[1] * self.up(b))))


class FusionPool(nn.Module):
    """swish(w0 * a + w1 * b + w2 * down(c)) with down = zero-padded SAME 3x3/2 max-pool."""

    def __init__(self):
        super().__init__()
        self.c = SameConv(3, 8, 3)
        self.a = SameConv(8, 8, 3, stride=2)
        self.b = SameConv(8, 8, 1)
        self.w = nn.Parameter(torch.tensor([1.0, 0.5, 2.0]))
        self.pool = nn.MaxPool2d(3, 2)
        self.pw = SameConv(8, 8, 1)

    def forward(self, x):
        c = self.c(x)
        a = self.a(c)
        b = self.b(a)
        w = fusion_weights(self.w)
        return self.pw(swish(w[0] * a + w[1] * b + w[2] * self.pool(same_pad(c, 3, 2))))


class SEBlock(nn.Module):
    """MBConv-style: expand, depthwise, squeeze-excite, project, residual."""

    def __init__(self):
        super().__init__()
        self.stem = SameConv(3, 8, 3, stride=2, bias=False)
        self.expand = SameConv(8, 32, 1, bias=False)
        self.dw = SameConv(32, 32, 3, groups=32, bias=False)
        self.reduce = SameConv(32, 2, 1)
        self.excite = SameConv(2, 32, 1)
        self.project = SameConv(32, 8, 1, bias=False)

    def forward(self, x):
        x = swish(self.stem(x))
        y = swish(self.expand(x))
        y = swish(self.dw(y))
        s = F.adaptive_avg_pool2d(y, 1)
        s = self.excite(swish(self.reduce(s)))
        y = torch.sigmoid(s) * y
        return self.project(y) + x


class ConvBatchNorm(nn.Module):
    """Conv + BN + swish and depthwise + BN; exported with BatchNormalization kept."""

    def __init__(self):
        super().__init__()
        self.conv = SameConv(3, 8, 3, stride=2, bias=False)
        self.bn0 = nn.BatchNorm2d(8, eps=1e-3)
        self.dw = SameConv(8, 8, 3, groups=8, bias=False)
        self.bn1 = nn.BatchNorm2d(8, eps=1e-3)
        self.pw = SameConv(8, 4, 1)
        self.bn2 = nn.BatchNorm2d(4, eps=1e-3)

    def forward(self, x):
        x = swish(self.bn0(self.conv(x)))
        x = swish(self.bn1(self.dw(x)))
        return self.bn2(self.pw(x))


class SeparableHead(nn.Module):
    def __init__(self, cin, cout):
        super().__init__()
        self.dw = SameConv(cin, cin, 3, groups=cin, bias=False)
        self.pw = SameConv(cin, cout, 1)

    def forward(self, x):
        return self.pw(self.dw(x))


class TinyHead(nn.Module):
    """Two pyramid levels and three heads laid out exactly as the network's: box (K=4),
    class (K=1, viewed (N,H,W,A,C) first, sigmoid after the level concat) and translation
    (xy K=2 and z K=1 from separate separable convs, concatenated per level as [dx, dy, tz])."""

    ANCHORS = 9

    def __init__(self):
        super().__init__()
        self.p3 = SameConv(3, 8, 3, stride=8)
        self.p4 = SameConv(8, 8, 3, stride=2)
        self.box = SeparableHead(8, self.ANCHORS * 4)
        self.cls = SeparableHead(8, self.ANCHORS * 1)
        self.txy = SeparableHead(8, self.ANCHORS * 2)
        self.tz = SeparableHead(8, self.ANCHORS * 1)

    def forward(self, x):
        p3 = swish(self.p3(x))
        levels = [p3, swish(self.p4(p3))]
        box, cls, trans = [], [], []
        for f in levels:
            b = self.box(f).permute(0, 2, 3, 1)
            box.append(b.contiguous().view(b.shape[0], -1, 4))
            c = self.cls(f).permute(0, 2, 3, 1)
            c = c.contiguous().view(c.shape[0], c.shape[1], c.shape[2], self.ANCHORS, 1)
            cls.append(c.contiguous().view(c.shape[0], -1, 1))
            xy = self.txy(f).permute(0, 2, 3, 1)
            z = self.tz(f).permute(0, 2, 3, 1)
            xy = xy.contiguous().view(xy.shape[0], -1, 2)
            z = z.contiguous().view(z.shape[0], -1, 1)
            trans.append(torch.cat((xy, z), dim=2))
        return levels[0], torch.cat(box, dim=1), torch.cat(cls, dim=1).sigmoid(), torch.cat(trans, dim=1)


class TinyHeadGeneral(TinyHead):
    """TinyHead's function written the way refactored heads write it, none of which the fast
    head path matches: box via a 5-D view permuted to NHWC, class with the sigmoid after the
    permute and a Gather on the class axis, translation concatenating the levels of xy and of z
    first and joining them afterwards, and a joint pose tensor cut back with Split and Slice."""

    def forward(self, x):
        p3 = swish(self.p3(x))
        levels = [p3, swish(self.p4(p3))]
        box, cls, xy, z = [], [], [], []
        for f in levels:
            b = self.box(f)
            n, _, h, w = b.shape
            box.append(b.view(n, self.ANCHORS, 4, h, w).permute(0, 3, 4, 1, 2).reshape(n, -1, 4))
            c = self.cls(f).permute(0, 2, 3, 1).sigmoid()
            c = c.reshape(n, h, w, self.ANCHORS, 1)[:, :, :, :, 0]
            cls.append(c.reshape(n, -1, 1))
            xy.append(self.txy(f).flatten(2).transpose(1, 2).reshape(n, -1, 2))
            z.append(self.tz(f).permute(0, 2, 3, 1).reshape(n, -1, 1))
        trans = torch.cat((torch.cat(xy, dim=1), torch.cat(z, dim=1)), dim=2)
        pose = torch.cat((torch.cat(box, dim=1), trans), dim=2)
        box_out, trans_out = torch.split(pose, [4, 3], dim=2)
        return levels[0], box_out, torch.cat(cls, dim=1), trans_out[:, :, 0:3]


class DataMovement(nn.Module):
    """Layout ops between convs, on NCHW activations the runtime stores NHWC: a channel Gather
    (not a progression), a spatial transpose, a channel concat and a channel Split, a slice
    broadcast back by Expand, a squeezed channel unsqueezed again, and an NCHW flatten (not one
    strided window over NHWC bytes)."""

    def __init__(self):
        super().__init__()
        self.stem = SameConv(3, 8, 3, stride=4)
        self.after_gather = SameConv(3, 4, 1)
        self.after_transpose = SameConv(8, 4, 3)
        self.after_concat = SameConv(16, 4, 1)
        self.after_split = SameConv(5, 4, 1)
        self.after_unsqueeze = SameConv(1, 4, 3)

    def forward(self, x):
        x = swish(self.stem(x))
        gathered = self.after_gather(x[:, [3, 0, 5]])
        transposed = self.after_transpose(x.transpose(2, 3))
        concat = self.after_concat(torch.cat((x, swish(x)), dim=1))
        _, rest = torch.split(x, [3, 5], dim=1)
        split = self.after_split(rest)
        corner = x[:, :, :1, :1].expand(x.shape) + x
        plane = self.after_unsqueeze(x[:, 2].unsqueeze(1))
        flat = x.reshape(1, -1, 4)
        return gathered, transposed, concat, split, corner, plane, flat


class TransposePair(nn.Module):
    """NCHW -> NHWC, a sigmoid and an add in NHWC, back to NCHW, into a conv: the sigmoid and the
    add move above the permute, the two permutes cancel, and no copy is left."""

    def __init__(self):
        super().__init__()
        self.a = SameConv(3, 8, 3, stride=4)
        self.b = SameConv(3, 8, 3, stride=4)
        self.c = SameConv(8, 4, 1)

    def forward(self, x):
        a = self.a(x).permute(0, 2, 3, 1).sigmoid()
        b = self.b(x).permute(0, 2, 3, 1)
        return self.c((a + b).permute(0, 3, 1, 2))


class Unsupported(nn.Module):
    """An op the converter does not know (Elu)."""

    def __init__(self):
        super().__init__()
        self.conv = SameConv(3, 8, 3)

    def forward(self, x):
        return F.elu(self.conv(x))


class ConcatConstant(nn.Module):
    """A concat of an activation with a constant tensor: data movement the runtime cannot do
    (Copy moves activations only), so it must be rejected, not converted."""

    def __init__(self):
        super().__init__()
        self.conv = SameConv(3, 8, 3)
        self.register_buffer("extra", torch.ones(1, 2, SIZE, SIZE))

    def forward(self, x):
        return torch.cat((self.conv(x), self.extra), dim=1)


class CastToInt(nn.Module):
    """Data movement on an activation cast to integers: not a float tensor the runtime stores."""

    def __init__(self):
        super().__init__()
        self.conv = SameConv(3, 8, 3)

    def forward(self, x):
        return self.conv(x).to(torch.int64).transpose(2, 3).to(torch.float32)


class Dilated(nn.Module):
    """A known op with an unsupported attribute (Conv dilations=2)."""

    def __init__(self):
        super().__init__()
        self.conv = nn.Conv2d(3, 8, 3, dilation=2, padding=2)

    def forward(self, x):
        return self.conv(x)


# name -> (module factory, output names, BN kept)
MODELS = {
    "conv_swish": (ConvSwish, ["out"], False),
    "zero_pad_max_pool": (ZeroPadMaxPool, ["zero_padded", "own_padded"], False),
    "fusion_upsample": (FusionUpsample, ["out"], False),
    "fusion_pool": (FusionPool, ["out"], False),
    "se_block": (SEBlock, ["out"], False),
    "conv_bn": (ConvBatchNorm, ["out"], True),
    "tiny_head": (TinyHead, ["feat", "regression", "classification", "translation_raw"], False),
    "tiny_head_general": (TinyHeadGeneral, ["feat", "regression", "classification", "translation_raw"], False),
    "transpose_pair": (TransposePair, ["out"], False),
    "data_movement": (DataMovement, ["gathered", "transposed", "concat", "split", "corner", "plane", "flat"], False),
}


def randomize_batch_norms(module, generator):
    for m in module.modules():
        if isinstance(m, nn.BatchNorm2d):
            n = m.num_features
            m.weight.data = torch.rand(n, generator=generator) + 0.5
            m.bias.data = torch.randn(n, generator=generator) * 0.1
            m.running_mean.data = torch.randn(n, generator=generator) * 0.1
            m.running_var.data = torch.rand(n, generator=generator) + 0.5


def export(module, sample, path, opset, output_names, keep_bn=False, dynamic=False):
    kwargs = {}
    if keep_bn:
        kwargs["training"] = torch.onnx.TrainingMode.PRESERVE
    if dynamic:
        kwargs["dynamic_axes"] = {"input": {2: "height", 3: "width"}}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        torch.onnx.export(module, sample, str(path), opset_version=opset, input_names=["input"],
                          output_names=output_names, **kwargs)


def write_gate_models(out_dir):
    """Hand-built graphs (torch never exports them) whose conversion the runtime's loader must
    stop: a Conv with kernel_shape [0,0] and a Resize with scales [1,1,0,0]."""
    from onnx import TensorProto, helper, numpy_helper

    def save(name, node, initializers):
        graph = helper.make_graph(
            [node], name, [helper.make_tensor_value_info("input", TensorProto.FLOAT, [1, 3, SIZE, SIZE])],
            [helper.make_tensor_value_info("out", TensorProto.FLOAT, None)],
            initializer=[numpy_helper.from_array(v, k) for k, v in initializers.items()])
        model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 13)], producer_name="gate")
        onnx.save(model, str(out_dir / f"{name}.onnx"))

    save("conv_kernel_zero", helper.make_node("Conv", ["input", "w"], ["out"], kernel_shape=[0, 0]),
         {"w": np.zeros((8, 3, 0, 0), np.float32)})
    save("resize_scales_zero", helper.make_node("Resize", ["input", "roi", "scales"], ["out"], mode="nearest"),
         {"roi": np.zeros((0,), np.float32), "scales": np.array([1, 1, 0, 0], np.float32)})


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    out_dir = Path(argv[1])
    out_dir.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(1)
    for name, (factory, outputs, keep_bn) in MODELS.items():
        torch.manual_seed(0)
        generator = torch.Generator().manual_seed(1)
        module = factory()
        randomize_batch_norms(module, generator)
        module.eval()
        sample = torch.randn(1, 3, SIZE, SIZE, generator=generator)
        with torch.no_grad():
            result = module(sample)
        result = result if isinstance(result, tuple) else (result,)
        for opset in OPSETS:
            base = out_dir / f"{name}_op{opset}"
            np.save(f"{base}.input.npy", sample.numpy())
            np.savez(f"{base}.reference.npz", **{k: v.numpy() for k, v in zip(outputs, result)})
            export(module, sample, f"{base}.onnx", opset, outputs, keep_bn)

    # For the rejection tests (opset 13 only).
    torch.manual_seed(0)
    sample = torch.randn(1, 3, SIZE, SIZE)
    export(Unsupported().eval(), sample, out_dir / "unsupported_op.onnx", 13, ["out"])
    export(Dilated().eval(), sample, out_dir / "unsupported_attribute.onnx", 13, ["out"])
    export(ConcatConstant().eval(), sample, out_dir / "concat_constant.onnx", 13, ["out"])
    export(CastToInt().eval(), sample, out_dir / "cast_to_int.onnx", 13, ["out"])
    export(ConvSwish().eval(), sample, out_dir / "dynamic_input.onnx", 13, ["out"], dynamic=True)
    export(ConvSwish().eval(), torch.randn(1, 3, 96, 96), out_dir / "size_96.onnx", 13, ["out"])
    write_gate_models(out_dir)
    (out_dir / "pass_models.stamp").write_text("ok\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
