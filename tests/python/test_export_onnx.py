"""One real export (opset 9 at 128, the original pipeline's format) plus CLI checks (docs/network.md, "Outputs")."""
import collections
import contextlib
import io
import sys
import tempfile
import unittest
import warnings
import zipfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))  # repository root

from tools import export_onnx, verify_onnx  # noqa: E402  (first: install hints if missing)
from tools.model.same_padding import Conv2dSamePadding  # noqa: E402
from tools.onnx_static_pad import static_pad_symbolic  # noqa: E402

import numpy as np  # noqa: E402
import onnx  # noqa: E402
import torch  # noqa: E402

SIZE = 128
OPSET = 9
NAMES = ["feat1", "feat2", "feat3", "feat4", "feat5",
         "regression", "classification", "rotation", "translation_raw", "hand"]


def expected_shapes(size):
    n = 9 * sum((size // 2 ** level) ** 2 for level in range(3, 8))
    feats = [(1, 64, size // 2 ** level, size // 2 ** level) for level in range(3, 8)]
    return dict(zip(NAMES, feats + [(1, n, 4), (1, n, 1), (1, n, 3), (1, n, 3), (1, n, 63)]))


def static_shape(value_info):
    return tuple(d.dim_value if d.HasField("dim_value") else None
                 for d in value_info.type.tensor_type.shape.dim)


class ExportTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out_dir = Path(cls.tmp.name)
        stdout = io.StringIO()
        with contextlib.redirect_stdout(stdout):
            cls.status = export_onnx.main(["--opset", str(OPSET), "--size", str(SIZE),
                                           "--out-dir", str(cls.out_dir)])
        cls.summary = stdout.getvalue()
        cls.base = cls.out_dir / f"egopose_op{OPSET}_{SIZE}"
        cls.model = onnx.load(str(cls.base) + ".onnx")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_files_and_summary(self):
        self.assertEqual(self.status, 0)
        for suffix in (".onnx", ".input.npy", ".reference.npz"):
            self.assertTrue(Path(str(self.base) + suffix).is_file(), suffix)
        self.assertIn("3,919,055", self.summary)
        self.assertIn(f"opset {OPSET}", self.summary)

    def test_checker_and_opset(self):
        onnx.checker.check_model(self.model)
        self.assertEqual([o.version for o in self.model.opset_import if o.domain in ("", "ai.onnx")],
                         [OPSET])

    def test_input_and_outputs(self):
        graph = self.model.graph
        self.assertEqual([i.name for i in graph.input], ["input"])
        self.assertEqual(static_shape(graph.input[0]), (1, 3, SIZE, SIZE))
        self.assertEqual([o.name for o in graph.output], NAMES)
        shapes = expected_shapes(SIZE)
        for output in graph.output:
            with self.subTest(output=output.name):
                self.assertEqual(static_shape(output), shapes[output.name])

    def test_node_counts_match_the_original_export(self):
        # A torch 1.13 re-export of the original at opset 9; Identity is not emitted here.
        counts = collections.Counter(n.op_type for n in self.model.graph.node)
        expected = {"Conv": 344, "Pad": 328, "Mul": 220, "Sigmoid": 164, "Add": 66, "Gather": 57,
                    "Reshape": 35, "Transpose": 30, "Relu": 24, "ReduceSum": 24, "Div": 24,
                    "GlobalAveragePool": 16, "MaxPool": 14, "Upsample": 12, "Concat": 10}
        for op, count in expected.items():
            with self.subTest(op=op):
                self.assertEqual(counts[op], count)
        self.assertEqual(counts["BatchNormalization"], 0)  # folded

    def test_pads_are_constant_zero_with_spec_patterns(self):
        patterns = collections.Counter()
        for node in self.model.graph.node:
            if node.op_type == "Pad":
                attrs = {a.name: onnx.helper.get_attribute_value(a) for a in node.attribute}
                self.assertEqual(attrs.get("mode", b"constant"), b"constant")
                self.assertEqual(attrs.get("value", 0.0), 0.0)
                patterns[tuple(attrs["pads"])] += 1
        self.assertEqual(patterns, {(0, 0, 0, 0, 0, 0, 0, 0): 193, (0, 0, 1, 1, 0, 0, 1, 1): 109,
                                    (0, 0, 0, 0, 0, 0, 1, 1): 17, (0, 0, 2, 2, 0, 0, 2, 2): 7,
                                    (0, 0, 1, 1, 0, 0, 2, 2): 2})

    def test_reference_and_input_files(self):
        sample = np.load(str(self.base) + ".input.npy")
        self.assertEqual(sample.shape, (1, 3, SIZE, SIZE))
        self.assertEqual(sample.dtype, np.float32)
        path = str(self.base) + ".reference.npz"
        with zipfile.ZipFile(path) as archive:  # the C++ side reads a stored (uncompressed) zip
            self.assertTrue(all(i.compress_type == zipfile.ZIP_STORED for i in archive.infolist()))
        reference = np.load(path)
        self.assertEqual(sorted(reference.files), sorted(NAMES))
        for name, shape in expected_shapes(SIZE).items():
            with self.subTest(output=name):
                self.assertEqual(reference[name].shape, shape)
                self.assertEqual(reference[name].dtype, np.float32)
                self.assertTrue(np.isfinite(reference[name]).all())

    def test_graph_reproduces_reference(self):
        rows = verify_onnx.compare_with_reference(self.base)
        self.assertEqual(len(rows), 10)
        for name, error, scale, ok in rows:
            with self.subTest(output=name):
                self.assertTrue(ok, f"{name}: max abs err {error:.3e} (max |ref| {scale:.3e})")


class CommandLineTest(unittest.TestCase):
    def run_main(self, argv):
        stderr = io.StringIO()
        with contextlib.redirect_stderr(stderr), self.assertRaises(SystemExit) as caught:
            export_onnx.main(argv)
        return caught.exception.code, stderr.getvalue()

    def test_size_not_multiple_of_128(self):
        code, message = self.run_main(["--size", "200", "--out-dir", tempfile.gettempdir()])
        self.assertEqual(code, 2)
        self.assertIn("multiple of 128", message)
        self.assertIn("200", message)

    def test_unsupported_opset(self):
        code, message = self.run_main(["--opset", "8"])
        self.assertEqual(code, 2)
        self.assertIn("--opset", message)

    def test_default_names(self):
        self.assertEqual(export_onnx.default_name(9, 256, False), "egopose_op9_256")
        self.assertEqual(export_onnx.default_name(13, 256, True), "egopose_op13_256_bn")

    def test_bad_checkpoint_is_a_clear_error(self):
        with tempfile.TemporaryDirectory() as tmp:
            garbage = Path(tmp) / "broken.pth"
            garbage.write_bytes(b"not a checkpoint")
            stderr = io.StringIO()
            with contextlib.redirect_stderr(stderr):
                status = export_onnx.main(["--checkpoint", str(garbage), "--size", "128",
                                           "--out-dir", tmp])
            self.assertEqual(status, 1)
            self.assertIn(str(garbage), stderr.getvalue())
            self.assertFalse(list(Path(tmp).glob("*.onnx")))


class StaticPadSymbolicTest(unittest.TestCase):
    def test_opset13_pad_is_one_node_with_constant_amounts(self):
        conv = Conv2dSamePadding(2, 2, 3, stride=2).eval()
        buffer = io.BytesIO()
        with static_pad_symbolic(13), torch.no_grad(), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # expected tracer warnings (static pad sizes)
            torch.onnx.export(conv, torch.randn(1, 2, 8, 8), buffer, opset_version=13)
        graph = onnx.load_from_string(buffer.getvalue()).graph
        ops = collections.Counter(n.op_type for n in graph.node)
        self.assertEqual(ops["Pad"], 1)
        self.assertEqual(ops["Slice"] + ops["ConstantOfShape"], 0)
        pad = next(n for n in graph.node if n.op_type == "Pad")
        amounts = next(n for n in graph.node if n.output[0] == pad.input[1])
        values = onnx.numpy_helper.to_array(amounts.attribute[0].t).tolist()
        self.assertEqual(values, [0, 0, 0, 0, 0, 0, 1, 1])


if __name__ == "__main__":
    unittest.main()
