"""SeparableConvBlock: depthwise 3x3 (no bias) -> pointwise 1x1 (bias) -> optional BN.

It has no activation of its own: the BiFPN applies Swish to its input, the heads apply
per-level BN + Swish after it.
"""
from torch import nn

from .batch_norm import batch_norm
from .same_padding import Conv2dSamePadding


class SeparableConvBlock(nn.Module):
    def __init__(self, in_channels, out_channels, norm=True):
        super().__init__()
        self.depthwise_conv = Conv2dSamePadding(in_channels, in_channels, 3,
                                                groups=in_channels, bias=False)
        self.pointwise_conv = Conv2dSamePadding(in_channels, out_channels, 1)
        self.norm = norm
        if norm:
            self.bn = batch_norm(out_channels)

    def forward(self, x):
        x = self.pointwise_conv(self.depthwise_conv(x))
        if self.norm:
            x = self.bn(x)
        return x
