"""One BiFPN cell with fast normalized fusion (EfficientDet-D0 settings, docs/network.md "Body")."""
import torch
from torch import nn

from .activations import Swish
from .batch_norm import batch_norm
from .same_padding import Conv2dSamePadding, MaxPool2dSamePadding
from .separable_conv import SeparableConvBlock

FUSION_EPS = 1e-4


def _projection(in_channels, out_channels):
    """1x1 conv (with bias) + BN; keys `<name>.0.conv.*` and `<name>.1.*`."""
    return nn.Sequential(Conv2dSamePadding(in_channels, out_channels, 1), batch_norm(out_channels))


def _fusion_weights(count):
    return nn.Parameter(torch.ones(count, dtype=torch.float32))


def _normalized(weights):
    weights = torch.relu(weights)
    return weights / (torch.sum(weights, dim=0) + FUSION_EPS)


class BiFPNCell(nn.Module):
    """Top-down then bottom-up fusion over P3..P7.

    The first cell builds P3..P7 from the backbone taps C3, C4, C5, and uses a second,
    separate projection of C4/C5 (`p4_down_channel_2`, `p5_down_channel_2`) for the
    bottom-up path.
    """

    def __init__(self, channels, backbone_channels=None):
        super().__init__()
        self.first_cell = backbone_channels is not None
        # Fusion weights: 2 inputs top-down, 3 bottom-up (2 for P7).
        self.p6_w1 = _fusion_weights(2)
        self.p5_w1 = _fusion_weights(2)
        self.p4_w1 = _fusion_weights(2)
        self.p3_w1 = _fusion_weights(2)
        self.p4_w2 = _fusion_weights(3)
        self.p5_w2 = _fusion_weights(3)
        self.p6_w2 = _fusion_weights(3)
        self.p7_w2 = _fusion_weights(2)

        for name in ("conv6_up", "conv5_up", "conv4_up", "conv3_up",
                     "conv4_down", "conv5_down", "conv6_down", "conv7_down"):
            setattr(self, name, SeparableConvBlock(channels, channels))
        self.upsample = nn.Upsample(scale_factor=2, mode="nearest")
        self.downsample = MaxPool2dSamePadding(3, 2)
        self.swish = Swish()

        if self.first_cell:
            c3, c4, c5 = backbone_channels
            self.p5_down_channel = _projection(c5, channels)
            self.p4_down_channel = _projection(c4, channels)
            self.p3_down_channel = _projection(c3, channels)
            self.p5_to_p6 = nn.Sequential(Conv2dSamePadding(c5, channels, 1), batch_norm(channels),
                                          MaxPool2dSamePadding(3, 2))
            self.p6_to_p7 = nn.Sequential(MaxPool2dSamePadding(3, 2))
            self.p4_down_channel_2 = _projection(c4, channels)
            self.p5_down_channel_2 = _projection(c5, channels)

    def _fuse(self, conv, weights, *inputs):
        w = _normalized(weights)
        total = w[0] * inputs[0]
        for i in range(1, len(inputs)):
            total = total + w[i] * inputs[i]
        return conv(self.swish(total))

    def forward(self, inputs):
        if self.first_cell:
            c3, c4, c5 = inputs
            p6_in = self.p5_to_p6(c5)
            p7_in = self.p6_to_p7(p6_in)
            p3_in = self.p3_down_channel(c3)
            p4_in = self.p4_down_channel(c4)
            p5_in = self.p5_down_channel(c5)
        else:
            p3_in, p4_in, p5_in, p6_in, p7_in = inputs

        up, down = self.upsample, self.downsample
        p6_td = self._fuse(self.conv6_up, self.p6_w1, p6_in, up(p7_in))
        p5_td = self._fuse(self.conv5_up, self.p5_w1, p5_in, up(p6_td))
        p4_td = self._fuse(self.conv4_up, self.p4_w1, p4_in, up(p5_td))
        p3_out = self._fuse(self.conv3_up, self.p3_w1, p3_in, up(p4_td))

        if self.first_cell:
            p4_in = self.p4_down_channel_2(c4)
            p5_in = self.p5_down_channel_2(c5)

        p4_out = self._fuse(self.conv4_down, self.p4_w2, p4_in, p4_td, down(p3_out))
        p5_out = self._fuse(self.conv5_down, self.p5_w2, p5_in, p5_td, down(p4_out))
        p6_out = self._fuse(self.conv6_down, self.p6_w2, p6_in, p6_td, down(p5_out))
        p7_out = self._fuse(self.conv7_down, self.p7_w2, p7_in, down(p6_out))
        return p3_out, p4_out, p5_out, p6_out, p7_out
