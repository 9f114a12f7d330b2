"""Deterministic, realistic stand-in weights for when no trained checkpoint is given.

"Realistic" means activations stay O(1) through the whole network and the outputs are
non-trivial: He-normal convs, BN affine near identity, positive BiFPN fusion weights
around 1, and BN running statistics measured on seeded image-like inputs at the export
size. Conv/BN/fusion weights depend only on the seed; BN running statistics depend on
the seed and the input size.
"""
import math
import re

import torch
from torch import nn

from .sample_images import smooth_random_images

CALIBRATION_IMAGES = 4
# Separate random streams so that weights, calibration and sample inputs never overlap.
CALIBRATION_STREAM = 1_000_003
SAMPLE_INPUT_STREAM = 2_000_003


_FUSION_WEIGHT_NAME = re.compile(r"p\d_w\d")  # BiFPN fusion weights, e.g. p6_w1


def _generator(seed):
    return torch.Generator().manual_seed(seed)


def _init_conv(conv, generator):
    fan_in = conv.weight[0].numel()  # (in / groups) * kh * kw
    conv.weight.normal_(0.0, math.sqrt(2.0 / fan_in), generator=generator)
    if conv.bias is not None:
        conv.bias.normal_(0.0, 0.05, generator=generator)


def _init_batch_norm(bn, generator):
    bn.weight.uniform_(0.9, 1.1, generator=generator)
    bn.bias.normal_(0.0, 0.05, generator=generator)


def _randomize(model, generator):
    # named_modules() / named_parameters() order is fixed by construction: deterministic.
    for module in model.modules():
        if isinstance(module, nn.Conv2d):
            _init_conv(module, generator)
        elif isinstance(module, nn.BatchNorm2d):
            _init_batch_norm(module, generator)
    for name, parameter in model.named_parameters():
        if _FUSION_WEIGHT_NAME.fullmatch(name.rsplit(".", 1)[-1]):
            parameter.uniform_(0.5, 1.5, generator=generator)


def _calibrate_batch_norm(model, images):
    """Set each BN's running mean/var to the statistics of its own input, in eval mode.

    BNs are visited in forward order within one eval-mode pass, so every BN sees inputs
    produced by already-calibrated upstream layers, exactly as at inference. (Train-mode
    calibration would normalize with per-batch statistics instead, which for small
    batches and small P6/P7 maps misses the image-to-image spread and lets activations
    grow several-fold in eval mode.)
    """
    def set_statistics(bn, inputs):
        x = inputs[0]
        bn.running_mean.copy_(x.mean(dim=(0, 2, 3)))
        bn.running_var.copy_(x.var(dim=(0, 2, 3), unbiased=False))
        bn.num_batches_tracked.fill_(1)

    norms = [m for m in model.modules() if isinstance(m, nn.BatchNorm2d)]
    hooks = [bn.register_forward_pre_hook(set_statistics) for bn in norms]
    try:
        model.eval()
        model(images)
    finally:
        for hook in hooks:
            hook.remove()
    model.eval()


@torch.no_grad()
def apply_seeded_weights(model, seed, size):
    """Fill `model` in place with weights derived from `seed`, BN statistics measured at
    `size` x `size`; returns it in eval mode."""
    _randomize(model, _generator(seed))
    # The sample input is part of the calibration set: a randomly initialised network's
    # activation scale varies several-fold from image to image (and with the input size),
    # so this keeps the exported reference input, which the C++ side compares against,
    # in the calibrated O(1) regime.
    others = smooth_random_images(CALIBRATION_IMAGES - 1, size, _generator(seed + CALIBRATION_STREAM))
    _calibrate_batch_norm(model, torch.cat([seeded_sample_input(size, seed), others]))
    return model


def seeded_sample_input(size, seed):
    """The (1, 3, size, size) input saved next to an export."""
    return smooth_random_images(1, size, _generator(seed + SAMPLE_INPUT_STREAM))
