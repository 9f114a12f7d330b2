"""Parameter counts, state_dict names/shapes and output shapes (docs/network.md)."""
import sys
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # repository root

from tools.model import HmdEgoPose, OUTPUT_NAMES, count_trainable_parameters  # noqa: E402
from tools.model.efficientnet import b0_block_configs  # noqa: E402

import torch  # noqa: E402


def parameter_count(module):
    return sum(p.numel() for p in module.parameters() if p.requires_grad)


class ParameterCountTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.model = HmdEgoPose().eval()
        cls.state = cls.model.state_dict()

    def test_total_trainable_parameters(self):
        self.assertEqual(count_trainable_parameters(self.model), 3_919_055)

    def test_split_per_component(self):
        expected = {"backbone_net": 3_595_388, "bifpn": 196_281, "regressor": 19_044,
                    "classifier": 17_289, "rotation_net": 18_459, "translation_net": 19_035,
                    "hand_net": 53_559}
        for name, count in expected.items():
            with self.subTest(component=name):
                self.assertEqual(parameter_count(getattr(self.model, name)), count)

    def test_state_dict_size(self):
        self.assertEqual(len(self.state), 1048)
        self.assertEqual(sum(k.endswith("num_batches_tracked") for k in self.state), 153)
        floats = sum(v.numel() for k, v in self.state.items() if not k.endswith("num_batches_tracked"))
        self.assertEqual(floats, 3_971_951)

    def test_sample_keys_and_shapes(self):
        expected = {
            "backbone_net.model._conv_stem.conv.weight": (32, 3, 3, 3),
            "backbone_net.model._bn0.running_var": (32,),
            "backbone_net.model._blocks.0._depthwise_conv.conv.weight": (32, 1, 3, 3),
            "backbone_net.model._blocks.0._se_reduce.conv.weight": (8, 32, 1, 1),
            "backbone_net.model._blocks.1._expand_conv.conv.weight": (96, 16, 1, 1),
            "backbone_net.model._blocks.1._se_reduce.conv.bias": (4,),
            "backbone_net.model._blocks.3._depthwise_conv.conv.weight": (144, 1, 5, 5),
            "backbone_net.model._blocks.15._se_expand.conv.weight": (1152, 48, 1, 1),
            "backbone_net.model._blocks.15._project_conv.conv.weight": (320, 1152, 1, 1),
            "backbone_net.model._blocks.15._bn2.num_batches_tracked": (),
            "bifpn.0.p6_w1": (2,), "bifpn.2.p4_w2": (3,), "bifpn.1.p7_w2": (2,),
            "bifpn.0.p3_down_channel.0.conv.weight": (64, 40, 1, 1),
            "bifpn.0.p4_down_channel_2.0.conv.bias": (64,),
            "bifpn.0.p5_down_channel_2.1.running_var": (64,),
            "bifpn.0.p5_to_p6.0.conv.weight": (64, 320, 1, 1),
            "bifpn.0.p5_to_p6.1.weight": (64,),
            "bifpn.2.conv7_down.depthwise_conv.conv.weight": (64, 1, 3, 3),
            "bifpn.1.conv3_up.pointwise_conv.conv.bias": (64,),
            "bifpn.0.conv4_down.bn.running_mean": (64,),
            "regressor.conv_list.2.pointwise_conv.conv.weight": (64, 64, 1, 1),
            "regressor.bn_list.4.2.weight": (64,),
            "regressor.header.pointwise_conv.conv.weight": (36, 64, 1, 1),
            "classifier.header.pointwise_conv.conv.bias": (9,),
            "rotation_net.initial_rotation.pointwise_conv.conv.weight": (27, 64, 1, 1),
            "translation_net.initial_translation_xy.pointwise_conv.conv.weight": (18, 64, 1, 1),
            "translation_net.initial_translation_z.pointwise_conv.conv.bias": (9,),
            "hand_net.initial_hand_coords.pointwise_conv.conv.weight": (567, 64, 1, 1),
            "hand_net.bn_list.0.0.running_mean": (64,),
        }
        for key, shape in expected.items():
            with self.subTest(key=key):
                self.assertIn(key, self.state)
                self.assertEqual(tuple(self.state[key].shape), shape)

    def test_absent_keys(self):
        self.assertNotIn("backbone_net.model._blocks.0._expand_conv.conv.weight", self.state)
        self.assertNotIn("bifpn.1.p3_down_channel.0.conv.weight", self.state)  # first cell only
        self.assertFalse(any("iterative_submodel" in k for k in self.state))  # iter=0
        self.assertFalse(any(k.startswith(("backbone_net.model._conv_head", "backbone_net.model._fc"))
                             for k in self.state))

    def test_registration_order_matches_original(self):
        # The original's --freeze_backbone froze the first 228 tensors: BiFPN 168,
        # regressor 42, classifier 18; our order must be the same.
        names = [n for n, _ in self.model.named_parameters()]
        self.assertTrue(all(n.startswith("bifpn.") for n in names[:168]))
        self.assertTrue(all(n.startswith("regressor.") for n in names[168:210]))
        self.assertTrue(all(n.startswith("classifier.") for n in names[210:228]))

    def test_block_table(self):
        configs = b0_block_configs()
        self.assertEqual(len(configs), 16)
        self.assertEqual([c.stride for c in configs], [1, 2, 1, 2, 1, 2, 1, 1, 1, 1, 1, 2, 1, 1, 1, 1])
        self.assertEqual([c.kernel for c in configs], [3, 3, 3, 5, 5, 3, 3, 3, 5, 5, 5, 5, 5, 5, 5, 3])
        blocks = self.model.backbone_net.model._blocks
        self.assertEqual([b.has_skip for b in blocks],
                         [False, False, True, False, True, False, True, True, False, True, True,
                          False, True, True, True, False])


class ForwardShapeTest(unittest.TestCase):
    def test_output_structure_at_128(self):
        model = HmdEgoPose().eval()
        with torch.no_grad():
            features, regression, classification, rotation, translation, hand = model(
                torch.zeros(1, 3, 128, 128))
        self.assertEqual([tuple(f.shape) for f in features],
                         [(1, 64, s, s) for s in (16, 8, 4, 2, 1)])
        n = 9 * sum((128 // 2 ** level) ** 2 for level in range(3, 8))
        self.assertEqual(n, 3069)
        self.assertEqual(tuple(regression.shape), (1, n, 4))
        self.assertEqual(tuple(classification.shape), (1, n, 1))
        self.assertEqual(tuple(rotation.shape), (1, n, 3))
        self.assertEqual(tuple(translation.shape), (1, n, 3))
        self.assertEqual(tuple(hand.shape), (1, n, 63))
        self.assertTrue(torch.all((classification >= 0) & (classification <= 1)))
        self.assertEqual(len(OUTPUT_NAMES), 10)

    def test_flattening_order(self):
        # Channel c = anchor * K + k of level P3 at (row, col) lands at (row * W + col) * 9 + anchor.
        model = HmdEgoPose().eval()
        with torch.no_grad():
            features = model.bifpn(model.backbone_net(torch.randn(1, 3, 128, 128)))
            head = model.rotation_net
            p3 = head.initial_rotation(head.trunk(features[0], 0))  # (1, 27, 16, 16)
            flat = head(features)
        row, col, anchor, k = 5, 11, 7, 2
        self.assertEqual(flat[0, (row * 16 + col) * 9 + anchor, k].item(),
                         p3[0, anchor * 3 + k, row, col].item())


if __name__ == "__main__":
    unittest.main()
