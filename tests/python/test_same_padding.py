"""TF-SAME padding amounts and zero-padded max-pools (docs/network.md, "Body")."""
import sys
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # repository root

from tools.model.same_padding import (  # noqa: E402  (first: install hint if torch is missing)
    Conv2dSamePadding, MaxPool2dSamePadding, same_padding_amounts)

import torch  # noqa: E402
import torch.nn.functional as F  # noqa: E402


class PaddingAmountTest(unittest.TestCase):
    def test_spec_amounts_at_even_sizes(self):
        expected = {(3, 1): (1, 1), (5, 1): (2, 2), (3, 2): (0, 1), (5, 2): (1, 2), (1, 1): (0, 0)}
        for size in (2, 4, 8, 16, 32, 64, 128, 256, 512):
            for (kernel, stride), amounts in expected.items():
                with self.subTest(size=size, kernel=kernel, stride=stride):
                    self.assertEqual(same_padding_amounts(size, kernel, stride), amounts)

    def test_formula_at_odd_sizes(self):
        # total = (ceil(n/s) - 1) * s - n + k, extra pixel at the end.
        self.assertEqual(same_padding_amounts(7, 3, 2), (1, 1))
        self.assertEqual(same_padding_amounts(7, 5, 2), (2, 2))
        self.assertEqual(same_padding_amounts(1, 3, 2), (1, 1))
        self.assertEqual(same_padding_amounts(1, 3, 1), (1, 1))

    def test_conv_matches_explicit_pad_and_output_size(self):
        torch.manual_seed(0)
        for kernel, stride in ((3, 1), (5, 1), (3, 2), (5, 2), (1, 1)):
            conv = Conv2dSamePadding(2, 3, kernel, stride=stride)
            x = torch.randn(1, 2, 16, 16)
            begin, end = same_padding_amounts(16, kernel, stride)
            expected = conv.conv(F.pad(x, [begin, end, begin, end]))
            with self.subTest(kernel=kernel, stride=stride):
                self.assertEqual(conv(x).shape[-1], -(-16 // stride))
                torch.testing.assert_close(conv(x), expected)


class ZeroPaddedMaxPoolTest(unittest.TestCase):
    def test_padding_is_zero_not_minus_infinity(self):
        pool = MaxPool2dSamePadding(3, 2)
        x = -1.0 - torch.rand(1, 2, 4, 4)  # all negative, as after a BN
        y = pool(x)
        self.assertEqual(tuple(y.shape), (1, 2, 2, 2))
        # Padding is (0, 1) on each axis: only the top-left window avoids the padded border.
        torch.testing.assert_close(y[..., 0, 0], x[..., :3, :3].amax(dim=(-2, -1)))
        self.assertTrue(torch.all(y[..., 0, 1] == 0))
        self.assertTrue(torch.all(y[..., 1, 0] == 0))
        self.assertTrue(torch.all(y[..., 1, 1] == 0))

    def test_two_by_two_map_pools_to_one_with_zero(self):
        # P6 -> P7 at 128 input: 2x2 -> 1x1, the window includes padded zeros.
        y = MaxPool2dSamePadding(3, 2)(-torch.ones(1, 1, 2, 2))
        self.assertEqual(tuple(y.shape), (1, 1, 1, 1))
        self.assertEqual(y.item(), 0.0)


if __name__ == "__main__":
    unittest.main()
