"""load_checkpoint: accepted layouts, strict key matching and clear errors (docs/network.md, "Weights and checkpoints")."""
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # repository root

from tools.model import CheckpointError, HmdEgoPose, load_checkpoint  # noqa: E402

import torch  # noqa: E402


class CheckpointTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        torch.manual_seed(1)
        cls.source = HmdEgoPose()
        with torch.no_grad():  # make running stats distinguishable from a fresh model
            for name, buffer in cls.source.named_buffers():
                if name.endswith("running_mean"):
                    buffer.normal_()
        cls.state = cls.source.state_dict()
        cls.tmp = tempfile.TemporaryDirectory()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def save(self, name, obj):
        path = Path(self.tmp.name) / name
        torch.save(obj, path)
        return path

    def assert_loads(self, path):
        target = load_checkpoint(HmdEgoPose(), path)
        loaded = target.state_dict()
        self.assertEqual(list(loaded), list(self.state))
        for key in ("backbone_net.model._conv_stem.conv.weight", "hand_net.bn_list.4.2.running_mean",
                    "bifpn.2.p7_w2", "regressor.header.pointwise_conv.conv.bias"):
            self.assertTrue(torch.equal(loaded[key], self.state[key]), key)

    def test_raw_and_prefixed_state_dicts(self):
        layouts = {
            "raw.pth": self.state,
            "model_prefix.pth": {"model." + k: v for k, v in self.state.items()},
            "model_module_prefix.pth": {"model.module." + k: v for k, v in self.state.items()},
            "wrapped.pth": {"state_dict": {"model." + k: v for k, v in self.state.items()}, "epoch": 3},
            "wrapped_model.pth": {"model": self.state},
        }
        for name, obj in layouts.items():
            with self.subTest(layout=name):
                self.assert_loads(self.save(name, obj))

    def test_missing_key_is_reported(self):
        state = {"model." + k: v for k, v in self.state.items()
                 if k != "translation_net.initial_translation_z.pointwise_conv.conv.bias"}
        path = self.save("missing.pth", state)
        with self.assertRaises(CheckpointError) as caught:
            load_checkpoint(HmdEgoPose(), path)
        message = str(caught.exception)
        self.assertIn(str(path), message)
        self.assertIn("1 missing key", message)
        self.assertIn("translation_net.initial_translation_z.pointwise_conv.conv.bias", message)
        self.assertNotIn("unexpected", message)
        self.assertIn("model.module.", message)  # says what layout is expected

    def test_unexpected_key_is_reported(self):
        state = dict(self.state)
        state["rotation_net.iterative_submodel.head.pointwise_conv.conv.bias"] = torch.zeros(27)
        path = self.save("extra.pth", {"model.module." + k: v for k, v in state.items()})
        with self.assertRaises(CheckpointError) as caught:
            load_checkpoint(HmdEgoPose(), path)
        message = str(caught.exception)
        self.assertIn("1 unexpected key", message)
        self.assertIn("rotation_net.iterative_submodel.head.pointwise_conv.conv.bias", message)
        self.assertIn("iter", message)  # hints at iterative refinement
        self.assertNotIn("missing", message)

    def test_wrong_shape_is_reported(self):
        state = dict(self.state)
        state["classifier.header.pointwise_conv.conv.bias"] = torch.zeros(810)  # COCO 90 classes
        with self.assertRaises(CheckpointError) as caught:
            load_checkpoint(HmdEgoPose(), self.save("coco_head.pth", state))
        self.assertIn("classifier.header.pointwise_conv.conv.bias", str(caught.exception))
        self.assertIn("(810,)", str(caught.exception))

    def test_garbage_file(self):
        path = Path(self.tmp.name) / "garbage.pth"
        path.write_bytes(b"this is not a checkpoint\x00\x01\x02" * 10)
        with self.assertRaises(CheckpointError) as caught:
            load_checkpoint(HmdEgoPose(), path)
        self.assertIn(str(path), str(caught.exception))
        self.assertIn("cannot read checkpoint", str(caught.exception))

    def test_missing_file(self):
        path = Path(self.tmp.name) / "does_not_exist.pth"
        with self.assertRaises(CheckpointError) as caught:
            load_checkpoint(HmdEgoPose(), path)
        self.assertIn(str(path), str(caught.exception))

    def test_not_a_state_dict(self):
        path = self.save("list.pth", [1, 2, 3])
        with self.assertRaises(CheckpointError) as caught:
            load_checkpoint(HmdEgoPose(), path)
        self.assertIn("not a state_dict", str(caught.exception))


if __name__ == "__main__":
    unittest.main()
