"""tools/average_checkpoints.py: the element-wise mean of the weights, the BatchNorm statistics
kept, the last checkpoint's record kept, and refusals (docs/syndrill.md)."""
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # repository root

import torch  # noqa: E402

from tools import average_checkpoints  # noqa: E402


def checkpoint(step, weight, running_mean):
    return {"model": {"conv.weight": weight, "bn.running_mean": running_mean,
                      "bn.num_batches_tracked": torch.tensor(7)},
            "optimizer": {"state": {}}, "step": step, "elapsed_s": 60.0 * step, "args": {"lr": 1e-4}}


class AverageCheckpointsTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = Path(self.tmp.name)
        generator = torch.Generator().manual_seed(3)
        self.weights = [torch.randn(5, 3, generator=generator) for _ in range(3)]
        self.mean = torch.randn(5, generator=generator)

    def tearDown(self):
        self.tmp.cleanup()

    def save(self, name, obj):
        path = self.dir / name
        torch.save(obj, path)
        return path

    def test_mean_of_weights_and_record_of_the_last(self):
        paths = [self.save(f"c{i}.pth", checkpoint(100 * (i + 1), w, self.mean)) for i, w in enumerate(self.weights)]
        out = self.dir / "avg.pth"
        average_checkpoints.main([str(p) for p in paths] + ["--out", str(out)])
        result = torch.load(out)
        expected = (self.weights[0] + self.weights[1] + self.weights[2]) / 3
        self.assertTrue(torch.allclose(result["model"]["conv.weight"], expected, atol=1e-6))
        self.assertTrue(torch.equal(result["model"]["bn.running_mean"], self.mean))
        self.assertEqual(int(result["model"]["bn.num_batches_tracked"]), 7)
        self.assertEqual(result["averaged_from"], [100, 200, 300])
        self.assertEqual(result["step"], 300)
        self.assertEqual(result["elapsed_s"], 18000.0)
        self.assertNotIn("optimizer", result)

    def test_refuses_different_batch_norm_statistics(self):
        a = self.save("a.pth", checkpoint(1, self.weights[0], self.mean))
        b = self.save("b.pth", checkpoint(2, self.weights[1], self.mean + 1))
        with self.assertRaises(SystemExit) as caught:
            average_checkpoints.main([str(a), str(b), "--out", str(self.dir / "x.pth")])
        self.assertIn("bn.running_mean", str(caught.exception.code))

    def test_refuses_what_is_not_a_training_checkpoint(self):
        a = self.save("a.pth", checkpoint(1, self.weights[0], self.mean))
        b = self.save("raw.pth", {"conv.weight": self.weights[1]})
        with self.assertRaises(SystemExit) as caught:
            average_checkpoints.main([str(a), str(b), "--out", str(self.dir / "x.pth")])
        self.assertIn("raw.pth", str(caught.exception.code))


if __name__ == "__main__":
    unittest.main()
