"""TF-style "SAME" padding, computed from the actual input size at run time (docs/network.md, "Body").

Both convolutions and max-pools pad with constant zeros via F.pad, as the original
Zylo117 code does. For max-pools this differs from true TF SAME pooling (-inf padding)
and must be reproduced, because pooled tensors come after BN and can be negative.
"""
import math

import torch.nn.functional as F
from torch import nn


def same_padding_amounts(size, kernel, stride):
    """Return (begin, end) padding for one spatial axis; the odd pixel goes at the end."""
    total = max((math.ceil(size / stride) - 1) * stride - size + kernel, 0)
    begin = total // 2
    return begin, total - begin


def pad_same(x, kernel, stride):
    """Zero-pad the last two axes of an NCHW tensor for a SAME kernel/stride."""
    height, width = x.shape[-2:]
    top, bottom = same_padding_amounts(int(height), kernel, stride)
    left, right = same_padding_amounts(int(width), kernel, stride)
    # A k1 conv pads by zero here too; the export then carries a no-op Pad node,
    # exactly as the original network does (193 all-zero Pads in an opset-9 export).
    return F.pad(x, [left, right, top, bottom])


class Conv2dSamePadding(nn.Module):
    """nn.Conv2d preceded by run-time SAME padding. The conv sits in `.conv` so that
    state_dict keys get the `.conv.` level of the original checkpoints."""

    def __init__(self, in_channels, out_channels, kernel_size, stride=1, groups=1, bias=True):
        super().__init__()
        self.conv = nn.Conv2d(in_channels, out_channels, kernel_size, stride=stride,
                              groups=groups, bias=bias)
        self.kernel_size = kernel_size
        self.stride = stride

    def forward(self, x):
        return self.conv(pad_same(x, self.kernel_size, self.stride))


class MaxPool2dSamePadding(nn.Module):
    """Max-pool with zero (not -inf) SAME padding."""

    def __init__(self, kernel_size=3, stride=2):
        super().__init__()
        self.pool = nn.MaxPool2d(kernel_size, stride)
        self.kernel_size = kernel_size
        self.stride = stride

    def forward(self, x):
        return self.pool(pad_same(x, self.kernel_size, self.stride))
