"""Anchors and camera files (docs/network.md), checked against independent arithmetic."""
import math
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # repository root

from tools import anchors  # noqa: E402  (first: explains how to install numpy if missing)

import numpy as np  # noqa: E402


def expected_anchor(size_level, row, col, scale_idx, ratio_idx):
    """Direct formula: w = base*scale/sqrt(ratio), h = base*scale*sqrt(ratio)."""
    stride = 2 ** size_level
    base = 4 * stride
    scale = float(np.float32(2 ** (scale_idx / 3)))
    ratio = (1.0, 0.5, 2.0)[ratio_idx]
    w = base * scale / math.sqrt(ratio)
    h = base * scale * math.sqrt(ratio)
    cx, cy = (col + 0.5) * stride, (row + 0.5) * stride
    return np.array([cx - w / 2, cy - h / 2, cx + w / 2, cy + h / 2])


class AnchorTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.boxes = anchors.anchors_for_size(256)
        cls.points = anchors.translation_anchors_for_size(256)

    def test_counts_and_dtype(self):
        self.assertEqual(self.boxes.shape, (12276, 4))
        self.assertEqual(self.points.shape, (12276, 3))
        self.assertEqual(self.boxes.dtype, np.float32)
        self.assertEqual(self.points.dtype, np.float32)
        self.assertEqual(anchors.anchors_for_size(512).shape, (49104, 4))
        self.assertEqual(anchors.translation_anchors_for_size(512).shape, (49104, 3))

    def test_first_anchors(self):
        np.testing.assert_array_equal(self.boxes[0], [-12, -12, 20, 20])
        np.testing.assert_array_equal(self.points[0], [4, 4, 8])

    def test_first_two_cells_written_by_hand(self):
        # Level P3 (stride 8, base 32), cells (row 0, col 0) and (0, 1): centres (4, 4) and (12, 4).
        # Half sizes by hand: ratio 1 -> 16 s; ratio 0.5 -> (16 s sqrt 2, 16 s / sqrt 2); ratio 2
        # swaps them; s = 1, 2^(1/3) = 1.2599211, 2^(2/3) = 1.5874011. Scale first, then ratio.
        half = [(16.0, 16.0), (22.627417, 11.313708), (11.313708, 22.627417),
                (20.158737, 20.158737), (28.508759, 14.254380), (14.254380, 28.508759),
                (25.398417, 25.398417), (35.918785, 17.959393), (17.959393, 35.918785)]
        expected = [[cx - hw, 4 - hh, cx + hw, 4 + hh] for cx in (4.0, 12.0) for hw, hh in half]
        np.testing.assert_allclose(self.boxes[:18], np.array(expected), rtol=0, atol=2e-5)
        np.testing.assert_array_equal(self.boxes[4], np.float32([-24.50876, -10.25438, 32.50876, 18.25438]))

    def test_level_offsets(self):
        self.assertEqual(anchors.level_offsets(256), [0, 9216, 11520, 12096, 12240])
        self.assertEqual(anchors.feature_map_sizes(256), [32, 16, 8, 4, 2])
        # Each level starts at its own first cell centre and stride.
        for offset, level in zip(anchors.level_offsets(256), range(3, 8)):
            half = 2 ** level / 2
            np.testing.assert_array_equal(self.points[offset], [half, half, 2 ** level])

    def test_values_against_direct_formula(self):
        offsets = anchors.level_offsets(256)
        sides = anchors.feature_map_sizes(256)
        cases = [  # (level, row, col, scale_idx, ratio_idx)
            (3, 0, 0, 0, 1), (3, 31, 31, 2, 2), (4, 3, 5, 2, 1),
            (5, 7, 2, 1, 0), (6, 1, 3, 0, 2), (7, 1, 1, 2, 2)]
        for level, row, col, scale_idx, ratio_idx in cases:
            side = sides[level - 3]
            a = scale_idx * 3 + ratio_idx  # EfficientPose order: scale first
            index = offsets[level - 3] + (row * side + col) * 9 + a
            with self.subTest(level=level, row=row, col=col, anchor=a):
                np.testing.assert_allclose(self.boxes[index],
                                           expected_anchor(level, row, col, scale_idx, ratio_idx),
                                           rtol=1e-6, atol=1e-5)
                stride = 2 ** level
                np.testing.assert_array_equal(self.points[index],
                                              [(col + 0.5) * stride, (row + 0.5) * stride, stride])

    def test_nine_anchors_share_a_centre(self):
        centres = (self.boxes[:, :2] + self.boxes[:, 2:]) / 2
        np.testing.assert_allclose(centres, self.points[:, :2], atol=1e-4)
        self.assertTrue(np.all(self.points.reshape(-1, 9, 3) == self.points.reshape(-1, 9, 3)[:, :1]))

    def test_files_are_one_savetxt_line(self):
        with tempfile.TemporaryDirectory() as tmp:
            self.assertEqual(anchors.main(["--size", "256", "--camera-params", "--out-dir", tmp]), 0)
            text = (Path(tmp) / "anchors_256.txt").read_text()
            self.assertEqual(text.count("\n"), 1)
            first = text.split(" ", 1)[0]
            self.assertEqual(first, "%.18e" % -12.0)
            np.testing.assert_array_equal(np.loadtxt(Path(tmp) / "anchors_256.txt"), self.boxes.ravel())
            np.testing.assert_array_equal(np.loadtxt(Path(tmp) / "translation_anchors_256.txt"),
                                          self.points.ravel())
            camera = np.loadtxt(Path(tmp) / "camera_params.txt")
            np.testing.assert_array_equal(camera, [480, 480, 128, 128, 1000, 1])
            hololens = np.loadtxt(Path(tmp) / "camera_params_hololens2.txt")
            self.assertEqual(hololens.shape, (6,))
            self.assertEqual(hololens[0], 687.7084133264314)
            webcam = np.loadtxt(Path(tmp) / "camera_params_webcam.txt")
            np.testing.assert_array_equal(webcam, [572.41137695, 573.57043457, 325.26110840,
                                                   242.04899597, 1000, 1])


if __name__ == "__main__":
    unittest.main()
