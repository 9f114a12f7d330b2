"""Seeded stand-in weights: deterministic, and realistic enough to exercise a runtime."""
import sys
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # repository root

from tools.model import HmdEgoPose  # noqa: E402  (first: install hint if torch is missing)
from tools.model.seeded_weights import apply_seeded_weights, seeded_sample_input  # noqa: E402

import torch  # noqa: E402


class SeededWeightsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        torch.set_num_threads(1)
        cls.model = apply_seeded_weights(HmdEgoPose(), 0, 256)
        cls.sample = seeded_sample_input(256, 0)
        with torch.no_grad():
            cls.features, *cls.heads = cls.model(cls.sample)

    def test_same_seed_same_bits_other_seed_differs(self):
        first = apply_seeded_weights(HmdEgoPose(), 3, 128).state_dict()
        again = apply_seeded_weights(HmdEgoPose(), 3, 128).state_dict()
        other = apply_seeded_weights(HmdEgoPose(), 4, 128).state_dict()
        self.assertTrue(all(torch.equal(first[k], again[k]) for k in first))
        self.assertFalse(torch.equal(first["backbone_net.model._conv_stem.conv.weight"],
                                     other["backbone_net.model._conv_stem.conv.weight"]))
        self.assertTrue(torch.equal(seeded_sample_input(128, 3), seeded_sample_input(128, 3)))

    def test_sample_input_looks_like_a_normalized_image(self):
        self.assertEqual(tuple(self.sample.shape), (1, 3, 256, 256))
        self.assertEqual(self.sample.dtype, torch.float32)
        self.assertGreaterEqual(self.sample.min().item(), -2.12)
        self.assertLessEqual(self.sample.max().item(), 2.65)
        self.assertLess(self.sample.min().item(), -1.9)
        self.assertGreater(self.sample.max().item(), 2.4)

    def test_parameters_are_plausible(self):
        state = self.model.state_dict()
        fusion = [v for k, v in state.items() if k.rsplit(".", 1)[-1] in ("p6_w1", "p4_w2", "p7_w2")]
        self.assertTrue(all(bool(torch.all(w > 0)) for w in fusion))
        gamma = state["bifpn.1.conv5_up.bn.weight"]
        self.assertTrue(bool(torch.all((gamma > 0.85) & (gamma < 1.15))))
        self.assertTrue(bool(torch.all(state["hand_net.bn_list.3.1.running_var"] > 0)))
        self.assertFalse(torch.all(state["backbone_net.model._bn0.running_mean"] == 0))

    def test_activations_stay_order_one(self):
        for level, feature in enumerate(self.features):
            with self.subTest(level=level):
                self.assertTrue(bool(torch.isfinite(feature).all()))
                self.assertGreater(feature.std().item(), 0.3)
                self.assertLess(feature.std().item(), 4.0)

    def test_outputs_are_not_trivial(self):
        for name, output in zip(("regression", "classification", "rotation", "translation", "hand"),
                                self.heads):
            with self.subTest(output=name):
                self.assertTrue(bool(torch.isfinite(output).all()))
                self.assertGreater(output.std().item(), 0.05)
        scores = self.heads[1]
        undecided = ((scores > 0.05) & (scores < 0.95)).float().mean().item()
        self.assertGreater(undecided, 0.5)  # not saturated at 0 or 1
        self.assertGreater((scores > 0.5).float().mean().item(), 0.1)
        self.assertLess((scores > 0.5).float().mean().item(), 0.9)


if __name__ == "__main__":
    unittest.main()
