"""Seeded, image-like network inputs: smooth RGB noise, ImageNet-normalized (docs/network.md, "Input").

Values fall in [(0 - mean) / std, (1 - mean) / std], i.e. about [-2.12, 2.64], like
real preprocessed frames, so exported reference outputs exercise realistic ranges.
"""
import torch
import torch.nn.functional as F

IMAGENET_MEAN = (0.485, 0.456, 0.406)
IMAGENET_STD = (0.229, 0.224, 0.225)
# Noise octaves as (grid cells across the image, weight): blobs plus fine texture. Mostly
# fine-grained, so that images are statistically alike and BN calibration generalizes.
_OCTAVES = ((16, 1.0), (64, 0.5), (256, 0.25))


def smooth_random_images(count, size, generator):
    """(count, 3, size, size) float32 normalized images from `generator`."""
    rgb = torch.zeros(count, 3, size, size)
    for cells, weight in _OCTAVES:
        cells = min(cells, size)
        noise = torch.rand(count, 3, cells, cells, generator=generator)
        rgb += weight * F.interpolate(noise, size=(size, size), mode="bilinear", align_corners=False)
    # Stretch each channel to the full [0, 1] range, as a well-exposed photo would be.
    flat = rgb.view(count, 3, -1)
    low = flat.min(dim=2).values.view(count, 3, 1, 1)
    high = flat.max(dim=2).values.view(count, 3, 1, 1)
    rgb = (rgb - low) / (high - low)
    mean = torch.tensor(IMAGENET_MEAN).view(1, 3, 1, 1)
    std = torch.tensor(IMAGENET_STD).view(1, 3, 1, 1)
    return ((rgb - mean) / std).float().contiguous()
