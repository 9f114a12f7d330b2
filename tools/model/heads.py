"""The five prediction heads (docs/network.md, "Body" and "Outputs").

Each head runs the same 3 SeparableConvBlocks on all 5 levels (weights shared across
levels), each followed by a level-specific BN and Swish, then a final SeparableConvBlock
(shared, no BN/activation). Outputs are flattened NCHW -> NHWC -> (N, H*W*anchors, K)
and the levels are concatenated P3..P7, so channel c = anchor * K + k.
"""
import torch
from torch import nn

from .activations import Swish
from .batch_norm import batch_norm
from .separable_conv import SeparableConvBlock

NUM_ANCHORS = 9
NUM_LEVELS = 5
NUM_LAYERS = 3
NUM_CLASSES = 1
NUM_HAND_VALUES = 21 * 3


def flatten_per_anchor(x, values_per_anchor):
    """(N, A*K, H, W) -> (N, H*W*A, K)."""
    x = x.permute(0, 2, 3, 1)
    return x.contiguous().view(x.shape[0], -1, values_per_anchor)


class HeadTrunk(nn.Module):
    """Shared convs + per-level BN/Swish; subclasses add the final layer(s)."""

    def __init__(self, channels):
        super().__init__()
        self.conv_list = nn.ModuleList(
            SeparableConvBlock(channels, channels, norm=False) for _ in range(NUM_LAYERS))
        self.bn_list = nn.ModuleList(
            nn.ModuleList(batch_norm(channels) for _ in range(NUM_LAYERS))
            for _ in range(NUM_LEVELS))
        self.swish = Swish()

    def trunk(self, feat, level):
        for conv, bn in zip(self.conv_list, self.bn_list[level]):
            feat = self.swish(bn(conv(feat)))
        return feat

    def predict_level(self, feat):
        raise NotImplementedError

    def forward(self, features):
        outputs = [self.predict_level(self.trunk(feat, level)) for level, feat in enumerate(features)]
        return torch.cat(outputs, dim=1)


class PerAnchorHead(HeadTrunk):
    """The trunk, then one final conv giving `values` numbers per anchor, held as attribute
    `final` (the name the original checkpoint gives it)."""

    def __init__(self, channels, final, values):
        super().__init__(channels)
        self.final_name = final
        self.values_per_anchor = values
        setattr(self, final, SeparableConvBlock(channels, NUM_ANCHORS * values, norm=False))

    def predict_level(self, feat):
        return flatten_per_anchor(getattr(self, self.final_name)(feat), self.values_per_anchor)


class BoxHead(PerAnchorHead):
    """`regression`: (ty, tx, th, tw) per anchor."""

    def __init__(self, channels):
        super().__init__(channels, "header", 4)


class ClassHead(HeadTrunk):
    """`classification`: sigmoid score per anchor and class; the logits instead while `emit_logits`
    is set (training: a focal loss on the clamped sigmoid gives a saturated anchor no gradient)."""

    def __init__(self, channels):
        super().__init__(channels)
        self.emit_logits = False
        self.header = SeparableConvBlock(channels, NUM_ANCHORS * NUM_CLASSES, norm=False)

    def predict_level(self, feat):
        x = self.header(feat).permute(0, 2, 3, 1)
        # Two-step view (N,H,W,A,C) then (N,-1,C), as in the original graph.
        x = x.contiguous().view(x.shape[0], x.shape[1], x.shape[2], NUM_ANCHORS, NUM_CLASSES)
        return x.contiguous().view(x.shape[0], -1, NUM_CLASSES)

    def forward(self, features):
        logits = super().forward(features)
        return logits if self.emit_logits else torch.sigmoid(logits)


class RotationHead(PerAnchorHead):
    """`rotation`: axis-angle / pi per anchor."""

    def __init__(self, channels):
        super().__init__(channels, "initial_rotation", 3)


class TranslationHead(HeadTrunk):
    """`translation_raw`: [dx, dy, tz] per anchor from two separate final convs."""

    def __init__(self, channels):
        super().__init__(channels)
        self.initial_translation_xy = SeparableConvBlock(channels, NUM_ANCHORS * 2, norm=False)
        self.initial_translation_z = SeparableConvBlock(channels, NUM_ANCHORS, norm=False)

    def predict_level(self, feat):
        xy = flatten_per_anchor(self.initial_translation_xy(feat), 2)
        z = flatten_per_anchor(self.initial_translation_z(feat), 1)
        return torch.cat((xy, z), dim=2)


class HandHead(PerAnchorHead):
    """`hand`: 21 joints x (x, y, z) per anchor."""

    def __init__(self, channels):
        super().__init__(channels, "initial_hand_coords", NUM_HAND_VALUES)
