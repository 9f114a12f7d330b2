"""EfficientNet-B0 backbone, Zylo117 variant, head/FC removed (docs/network.md, "Body").

Attribute names (_conv_stem, _bn0, _blocks, _expand_conv, ...) are chosen so that the
state_dict keys match the original checkpoints (docs/network.md, "Weights and checkpoints").
"""
from collections import namedtuple

import torch
from torch import nn

from .activations import Swish
from .batch_norm import batch_norm
from .same_padding import Conv2dSamePadding

BlockConfig = namedtuple("BlockConfig", "in_channels out_channels kernel stride expand")

# B0 stages as (repeats, kernel, stride, expand, in, out); width/depth multipliers are 1.0.
_B0_STAGES = [
    (1, 3, 1, 1, 32, 16),
    (2, 3, 2, 6, 16, 24),
    (2, 5, 2, 6, 24, 40),
    (3, 3, 2, 6, 40, 80),
    (3, 5, 1, 6, 80, 112),
    (4, 5, 2, 6, 112, 192),
    (1, 3, 1, 6, 192, 320),
]
SE_RATIO = 0.25
STEM_CHANNELS = 32


def b0_block_configs():
    """The 16 MBConv blocks; repeats after the first of a stage use stride 1 and in == out."""
    configs = []
    for repeats, kernel, stride, expand, in_ch, out_ch in _B0_STAGES:
        configs.append(BlockConfig(in_ch, out_ch, kernel, stride, expand))
        configs.extend(BlockConfig(out_ch, out_ch, kernel, 1, expand) for _ in range(repeats - 1))
    return configs


class MBConvBlock(nn.Module):
    """Inverted residual block with squeeze-and-excitation."""

    def __init__(self, config):
        super().__init__()
        self.config = config
        expanded = config.in_channels * config.expand
        if config.expand != 1:
            self._expand_conv = Conv2dSamePadding(config.in_channels, expanded, 1, bias=False)
            self._bn0 = batch_norm(expanded)
        self._depthwise_conv = Conv2dSamePadding(expanded, expanded, config.kernel,
                                                 stride=config.stride, groups=expanded, bias=False)
        self._bn1 = batch_norm(expanded)
        # The SE width comes from the block *input* width, not the expanded one.
        squeezed = max(1, int(config.in_channels * SE_RATIO))
        self._se_reduce = Conv2dSamePadding(expanded, squeezed, 1)
        self._se_expand = Conv2dSamePadding(squeezed, expanded, 1)
        self._project_conv = Conv2dSamePadding(expanded, config.out_channels, 1, bias=False)
        self._bn2 = batch_norm(config.out_channels)
        self._swish = Swish()
        self.has_skip = config.stride == 1 and config.in_channels == config.out_channels

    def forward(self, inputs):
        x = inputs
        if self.config.expand != 1:
            x = self._swish(self._bn0(self._expand_conv(x)))
        x = self._swish(self._bn1(self._depthwise_conv(x)))
        squeezed = nn.functional.adaptive_avg_pool2d(x, 1)
        squeezed = self._se_expand(self._swish(self._se_reduce(squeezed)))
        x = torch.sigmoid(squeezed) * x
        x = self._bn2(self._project_conv(x))
        if self.has_skip:
            x = x + inputs
        return x


class EfficientNetB0(nn.Module):
    """Stem + 16 MBConv blocks (no conv head, pooling or classifier)."""

    def __init__(self):
        super().__init__()
        self._conv_stem = Conv2dSamePadding(3, STEM_CHANNELS, 3, stride=2, bias=False)
        self._bn0 = batch_norm(STEM_CHANNELS)
        self._blocks = nn.ModuleList(MBConvBlock(c) for c in b0_block_configs())
        self._swish = Swish()


class BackboneNet(nn.Module):
    """Runs EfficientNet-B0 and returns the C3, C4, C5 taps (strides 8, 16, 32).

    A tap is the tensor entering each stride-2 block, plus the last block's output;
    the original keeps the last three of those.
    """

    def __init__(self):
        super().__init__()
        self.model = EfficientNetB0()

    def forward(self, x):
        net = self.model
        x = net._swish(net._bn0(net._conv_stem(x)))
        taps = []
        for block in net._blocks:
            if block.config.stride == 2:
                taps.append(x)
            x = block(x)
        taps.append(x)
        c3, c4, c5 = taps[-3:]
        return c3, c4, c5
