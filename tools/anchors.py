#!/usr/bin/env python3
"""Anchor and camera-parameter files for the HMD-EgoPose decoder (docs/network.md, "Anchors").

Anchors are the EfficientPose ones: levels P3..P7 (strides 8..128), base size 4 * stride,
ratios (h/w) [1, 0.5, 2], scales 2^(0, 1/3, 2/3) stored as float32, and the nine anchors of a
cell ordered scale first: a = scale_idx * 3 + ratio_idx (EfficientPose repeats the scales and
tiles the ratios; keras-retinanet does the opposite, which is not what the network was trained
with). Math in float64, result cast to float32; order P3..P7, then row, column, anchor. Files
are one line of numpy savetxt '%.18e' values, row-major.

  /usr/bin/python3 tools/anchors.py --size 256 --size 512 --camera-params --out-dir DIR
"""
import argparse
import sys
from pathlib import Path

if __package__ in (None, ""):  # run as a script: make `tools` importable
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tools.dependencies import require_modules  # noqa: E402

require_modules("numpy")  # says what to install if it is missing

import numpy as np  # noqa: E402

LEVELS = (3, 4, 5, 6, 7)
RATIOS = np.array([1.0, 0.5, 2.0], dtype=np.float32)
SCALES = np.array([2 ** 0, 2 ** (1.0 / 3.0), 2 ** (2.0 / 3.0)], dtype=np.float32)
ANCHORS_PER_LOCATION = len(SCALES) * len(RATIOS)
SIZE_MULTIPLE = 2 ** LEVELS[-1]  # P7 stride
SIZE_BASE_FACTOR = 4  # base anchor size = 4 * stride
TEXT_FORMAT = "%.18e"

# [fx, fy, px, py, tz_scale, image_scale] (docs/network.md, "Camera").
CAMERA_FILES = {
    "camera_params.txt": (480.0, 480.0, 128.0, 128.0, 1000.0, 1.0),  # dataset, 256x256
    "camera_params_hololens2.txt": (687.7084133264314, 688.8967461985196,
                                    435.87585657815976, 242.48218786961218, 1000.0, 1.0),  # PV 896x504
    "camera_params_webcam.txt": (572.41137695, 573.57043457, 325.26110840, 242.04899597,
                                 1000.0, 1.0),  # LINEMOD 640x480
}


def feature_map_sizes(size):
    """Side of the P3..P7 maps for a square input: ceil(size / 2^level)."""
    return [(size + 2 ** level - 1) // 2 ** level for level in LEVELS]


def level_offsets(size):
    """Flat index of the first anchor of each level, P3..P7."""
    counts = [side * side * ANCHORS_PER_LOCATION for side in feature_map_sizes(size)]
    return [int(v) for v in np.concatenate([[0], np.cumsum(counts)[:-1]])]


def _base_boxes(base_size):
    """(9, 4) float64 boxes centred on 0, anchor a = scale_idx * 3 + ratio_idx."""
    boxes = np.zeros((ANCHORS_PER_LOCATION, 4))
    for a in range(ANCHORS_PER_LOCATION):
        scale = np.float64(SCALES[a // len(RATIOS)])
        ratio = np.float64(RATIOS[a % len(RATIOS)])
        side = base_size * scale
        # Width from the square's area, then height = width * ratio: the original's
        # order of operations, which keeps the float64 rounding identical.
        width = np.sqrt(side * side / ratio)
        height = width * ratio
        boxes[a] = (-0.5 * width, -0.5 * height, 0.5 * width, 0.5 * height)
    return boxes


def _level_centres(side, stride):
    """(side*side, 2) float64 cell centres (x, y), row-major."""
    coords = (np.arange(side) + 0.5) * stride
    xs, ys = np.meshgrid(coords, coords)
    return np.stack([xs.ravel(), ys.ravel()], axis=1)


def anchors_for_size(size):
    """(N, 4) float32 anchors (x1, y1, x2, y2) for a size x size input."""
    levels = []
    for level, side in zip(LEVELS, feature_map_sizes(size)):
        stride = 2 ** level
        centres = _level_centres(side, stride)
        boxes = _base_boxes(SIZE_BASE_FACTOR * stride)
        shifted = np.tile(centres, 2)[:, None, :] + boxes[None, :, :]
        levels.append(shifted.reshape(-1, 4))
    return np.concatenate(levels).astype(np.float32)


def translation_anchors_for_size(size):
    """(N, 3) float32 translation anchors (cx, cy, stride), shared by the 9 anchors of a cell."""
    levels = []
    for level, side in zip(LEVELS, feature_map_sizes(size)):
        stride = 2 ** level
        centres = np.repeat(_level_centres(side, stride), ANCHORS_PER_LOCATION, axis=0)
        strides = np.full((len(centres), 1), float(stride))
        levels.append(np.concatenate([centres, strides], axis=1))
    return np.concatenate(levels).astype(np.float32)


def write_one_line(path, values):
    """numpy savetxt of all values on a single line, '%.18e', space-separated."""
    np.savetxt(path, np.asarray(values).reshape(1, -1), fmt=TEXT_FORMAT)


def write_anchor_files(out_dir, size):
    out_dir = Path(out_dir)
    paths = [out_dir / f"anchors_{size}.txt", out_dir / f"translation_anchors_{size}.txt"]
    write_one_line(paths[0], anchors_for_size(size))
    write_one_line(paths[1], translation_anchors_for_size(size))
    return paths


def write_camera_files(out_dir):
    paths = []
    for name, values in CAMERA_FILES.items():
        paths.append(Path(out_dir) / name)
        write_one_line(paths[-1], np.array(values, dtype=np.float64))
    return paths


def parse_args(argv):
    parser = argparse.ArgumentParser(description="Write HMD-EgoPose anchor and camera files.")
    parser.add_argument("--size", type=int, action="append",
                        help=f"input size (repeatable; default 256), a multiple of {SIZE_MULTIPLE}")
    parser.add_argument("--camera-params", action="store_true",
                        help="also write camera_params*.txt")
    parser.add_argument("--out-dir", type=Path, default=Path("."), help="output directory (default: .)")
    args = parser.parse_args(argv)
    args.size = args.size or [256]
    for size in args.size:
        if size <= 0 or size % SIZE_MULTIPLE != 0:
            parser.error(f"--size must be a positive multiple of {SIZE_MULTIPLE} (the P7 stride), got {size}")
    return args


def main(argv=None):
    args = parse_args(argv)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    for size in args.size:
        for path in write_anchor_files(args.out_dir, size):
            print(path)
    if args.camera_params:
        for path in write_camera_files(args.out_dir):
            print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
