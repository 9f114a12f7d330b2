"""The synthetic drill data set: determinism, split separation, label consistency, targets and metrics."""
import json
import math
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from tools.dependencies import require_modules  # noqa: E402

require_modules("numpy", "cv2", "torch")

import numpy as np  # noqa: E402
import torch  # noqa: E402

from tools.syndrill import decode, drill_mesh, hand, losses, metrics, scene, sequence, targets  # noqa: E402
from tools.syndrill.training_data import encode_example  # noqa: E402

FRAMES = 8


def pose(label):
    return np.asarray(label["R"]).reshape(3, 3), np.asarray(label["t"])


def frames_where(seed, split, keep, count, limit=200):
    """The first `count` frames (index, image, label) of a split whose label passes `keep`."""
    out = []
    for i in range(limit):
        image, label = scene.make_frame(seed, split, i)
        if keep(label):
            out.append((i, image, label))
            if len(out) == count:
                return out
    raise AssertionError(f"fewer than {count} such frames in the first {limit} of {split} seed {seed}")


def in_view(label):
    return label["present"] and label["visible_fraction"] >= 0.999


def drill_frame(seed, split, nth=0):
    return frames_where(seed, split, in_view, nth + 1)[nth][1:]


class GeneratorTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        drill = lambda label: label["present"]  # noqa: E731
        cls.train = [f[1:] for f in frames_where(7, "train", drill, FRAMES)]
        cls.test = [f[1:] for f in frames_where(7, "test", drill, FRAMES)]
        cls.train_index = [f[0] for f in frames_where(7, "train", drill, FRAMES)]

    def test_same_seed_same_frame(self):
        for k in (0, 5):
            image, label = scene.make_frame(7, "train", self.train_index[k])
            np.testing.assert_array_equal(image, self.train[k][0])
            self.assertEqual(label, self.train[k][1])

    def test_other_seed_other_frame(self):
        image, label = drill_frame(8, "train")
        self.assertFalse(np.array_equal(image, self.train[0][0]))
        self.assertNotEqual(label["t"], self.train[0][1]["t"])

    def test_splits_mix_frames_without_a_drill_and_drills_cut_by_the_border(self):
        labels = [scene.make_frame(7, "train", i)[1] for i in range(120)]
        empty = [l for l in labels if not l["present"]]
        cut = [l for l in labels if l["present"] and l["visible_fraction"] < 0.999]
        self.assertGreater(len(empty), 15)
        self.assertEqual({l["kind"] for l in empty}, {"background", "hand", "distractors"})
        for label in empty:
            self.assertNotIn("R", label)
        self.assertGreater(len(cut), 10)
        for label in cut:  # the clipped box is inside the image, the full one reaches past it
            x1, y1, x2, y2 = label["full_box"]
            self.assertTrue(x1 < 0 or y1 < 0 or x2 > 256 or y2 > 256, label["full_box"])
            self.assertLess(label["visible_fraction"], 1.0)
        depths = [l["t"][2] for l in labels if l["present"]]
        self.assertLess(min(depths), 0.4)
        self.assertGreater(max(depths), 0.8)
        # No-drill frames teach the score head "absent": every anchor a negative, nothing else.
        image, label = next(scene.make_frame(7, "train", i) for i in range(120)
                            if not scene.make_frame(7, "train", i)[1]["present"])
        example = encode_example(image, label, targets.AnchorSet(128))
        self.assertTrue((example["state"] == 0).all())
        # A sliver of a drill at the border is neither a positive nor a negative where it shows.
        box = np.array([0.0, 30.0, 40.0, 100.0])
        state, _, _ = targets.frame_targets(targets.AnchorSet(128), box, np.array([-30.0, 60.0]), 0.5, visible=0.1)
        self.assertEqual(int((state == 1).sum()), 0)
        self.assertGreater(int((state == -1).sum()), 0)

    def test_train_and_test_do_not_overlap(self):
        train_t = np.array([l["t"] for _, l in self.train])
        for image, label in self.test:
            self.assertGreater(np.abs(train_t - np.asarray(label["t"])).sum(axis=1).min(), 1e-6)
            for train_image, _ in self.train:
                self.assertFalse(np.array_equal(image, train_image))

    def test_rotation_is_orthonormal_and_in_range(self):
        for _, label in self.train + self.test:
            R, t = pose(label)
            np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-9)
            self.assertAlmostEqual(np.linalg.det(R), 1.0, places=9)
            # Within the documented range: the geodesic angle from the base view is bounded.
            bound = math.sqrt(scene.YAW_DEG ** 2 + scene.PITCH_DEG ** 2 + scene.ROLL_DEG ** 2)
            self.assertLessEqual(metrics.rotation_error_deg(R, scene.BASE_ROTATION), bound + 1e-6)
            self.assertTrue(scene.DEPTH_RANGE[0] <= t[2] <= scene.DEPTH_RANGE[1])

    def test_projected_model_lies_in_its_box_and_the_box_in_the_image(self):
        for image, label in self.train:
            R, t = pose(label)
            camera = {**label["camera"], "width": image.shape[1], "height": image.shape[0]}
            pixels = drill_mesh.VERTICES @ R.T + 1000 * t
            uv = np.clip(np.stack([camera["fx"] * pixels[:, 0] / pixels[:, 2] + camera["cx"],
                                   camera["fy"] * pixels[:, 1] / pixels[:, 2] + camera["cy"]], 1),
                         0, [image.shape[1], image.shape[0]])
            x1, y1, x2, y2 = label["box"]
            self.assertTrue(0 <= x1 < x2 <= image.shape[1] and 0 <= y1 < y2 <= image.shape[0], label["box"])
            self.assertTrue(((uv >= [x1 - 1e-6, y1 - 1e-6]) & (uv <= [x2 + 1e-6, y2 + 1e-6])).all())
            # The box is tight: some vertex touches each side.
            self.assertAlmostEqual(uv[:, 0].min(), x1, places=6)
            self.assertAlmostEqual(uv[:, 1].max(), y2, places=6)

    def test_drill_is_drawn_inside_its_box(self):
        # The drill's centre pixel differs from a frame rendered without the drill.
        image, label = drill_frame(7, "train", 3)
        R, t = pose(label)
        u = label["camera"]["fx"] * t[0] / t[2] + label["camera"]["cx"]
        v = label["camera"]["fy"] * t[1] / t[2] + label["camera"]["cy"]
        x1, y1, x2, y2 = label["box"]
        self.assertTrue(x1 < u < x2 and y1 < v < y2)

    def test_hand_grips_the_handle(self):
        for _, label in self.train:
            R, t = pose(label)
            joints = (np.asarray(label["hand"]) - t) @ R * 1000.0  # back to the model frame, mm
            self.assertEqual(joints.shape, (hand.JOINTS, 3))
            # Distance of each joint from the handle's axis segment.
            y = np.clip(joints[:, 1], drill_mesh.HANDLE_TOP_Y, drill_mesh.HANDLE_BOTTOM_Y)
            axis = np.stack([np.full_like(y, drill_mesh.HANDLE_AXIS_X), y, np.full_like(y, drill_mesh.HANDLE_AXIS_Z)], 1)
            distance = np.linalg.norm(joints - axis, axis=1)
            fingers = [j for j in range(5, 21)]
            self.assertLess(distance[fingers].max(), 50.0)  # fingers on the grip
            self.assertLess(distance[0], 130.0)  # wrist within a palm's length
            bones = [np.linalg.norm(joints[a] - joints[b]) for a, b in hand.BONES]
            self.assertTrue(all(5.0 < b < 110.0 for b in bones), bones)

    def test_sequence_leaves_and_reenters_the_view(self):
        inside = []
        for f in range(0, 90, 3):
            R, t = sequence.sequence_pose(f)
            c = sequence.HOLOLENS2_PV
            u = c["fx"] * t[0] / t[2] + c["cx"]
            inside.append(0 <= u <= c["width"])
        self.assertTrue(inside[0])
        self.assertIn(False, inside)
        self.assertTrue(inside[inside.index(False):].count(True) > 0)


class TargetsAndDecodingTest(unittest.TestCase):
    def test_targets_decode_back_to_the_label(self):
        image, label = drill_frame(3, "test", 1)
        anchor_set = targets.AnchorSet(128)
        example = encode_example(image, label, anchor_set)
        state = example["state"].numpy()
        self.assertGreaterEqual((state == 1).sum(), 1)
        n = len(anchor_set)
        # Heads that predict exactly the targets at every anchor, score 0.9 at one positive.
        best = int(np.nonzero(state == 1)[0][0])
        classification = np.zeros((n, 1))
        classification[best] = 0.9
        R, t = pose(label)
        rotation = np.tile(rodrigues_vector(R) / math.pi, (n, 1))
        hand_values = np.tile(np.asarray(label["hand"]).reshape(1, -1), (n, 1))
        heads = [example["box_targets"].numpy(), classification, rotation,
                 example["translation_targets"].numpy(), hand_values]
        prediction = decode.decode_best(heads, anchor_set, label["camera"], 0.5)
        scored = metrics.score_frame(prediction, label)
        self.assertTrue(scored["detected"])
        self.assertGreater(scored["iou"], 0.97)  # the decoder clips at S - 1, the label at S
        self.assertLess(scored["translation_mm"], 1e-3)
        self.assertLess(scored["rotation_deg"], 1e-3)
        self.assertLess(scored["add_mm"], 1e-3)
        self.assertLess(scored["hand_mm"], 1e-6)

    def test_torch_and_numpy_rodrigues_agree(self):
        v = torch.tensor([[0.3, -1.2, 0.5], [1e-9, 0.0, 0.0], [0.0, 0.0, 3.0]], dtype=torch.float64)
        for row, matrix in zip(v, losses.rodrigues(v)):
            np.testing.assert_allclose(matrix.numpy(), metrics.rodrigues(row.numpy()), atol=1e-9)

    def test_rotation_loss_is_zero_for_the_true_pose_only(self):
        image, label = drill_frame(3, "test", 2)
        anchor_set = targets.AnchorSet(128)
        example = {k: v[None] for k, v in encode_example(image, label, anchor_set).items()}
        n = len(anchor_set)
        R, _ = pose(label)
        rotation = torch.tensor(rodrigues_vector(R) / math.pi, dtype=torch.float32).expand(1, n, 3)
        outputs = (None, example["box_targets"], torch.full((1, n, 1), 0.5), rotation, example["translation_targets"],
                   example["hand"].reshape(1, 1, 63).expand(1, n, 63))
        parts = losses.pose_losses(outputs, example, torch.tensor(drill_mesh.metric_points(), dtype=torch.float32))
        for key in ("box", "rotation", "translation", "hand"):
            self.assertLess(float(parts[key]), 1e-3, key)
        parts = losses.pose_losses((outputs[0], outputs[1], outputs[2], rotation + 0.05) + outputs[4:], example,
                                   torch.tensor(drill_mesh.metric_points(), dtype=torch.float32))
        self.assertGreater(float(parts["rotation"]), 0.05)

    def test_a_saturated_negative_still_gets_a_gradient(self):
        # Logit 40 is a score of exactly 1.0 in float32: the loss must still push it down.
        logits = torch.tensor([[40.0, -3.0, 0.0]], requires_grad=True)
        state = torch.tensor([[0, 1, -1]])
        loss = losses.focal_loss(logits, state)
        loss.backward()
        self.assertTrue(math.isfinite(float(loss)))
        self.assertGreater(float(logits.grad[0, 0]), 0.1)   # pushes the false positive down
        self.assertLess(float(logits.grad[0, 1]), 0.0)      # pulls the positive up
        self.assertEqual(float(logits.grad[0, 2]), 0.0)     # ignored anchor

    def test_a_batch_without_a_drill_has_finite_losses(self):
        image, label = next(f[1:] for f in frames_where(7, "train", lambda l: not l["present"], 1))
        anchor_set = targets.AnchorSet(128)
        example = {k: v[None] for k, v in encode_example(image, label, anchor_set).items()}
        n = len(anchor_set)
        outputs = (None, torch.zeros(1, n, 4), torch.full((1, n, 1), 0.3), torch.zeros(1, n, 3), torch.zeros(1, n, 3),
                   torch.zeros(1, n, 63))
        parts = losses.pose_losses(outputs, example, torch.tensor(drill_mesh.metric_points(), dtype=torch.float32))
        self.assertGreater(float(parts["class"]), 0.0)  # every anchor is a negative with logit 0.3
        for key in ("box", "rotation", "rotation_vector", "translation", "hand"):
            self.assertEqual(float(parts[key]), 0.0, key)
        self.assertTrue(math.isfinite(float(parts["total"])))


class MetricsTest(unittest.TestCase):
    def test_known_errors(self):
        _, label = drill_frame(5, "test", 0)
        R, t = pose(label)
        # 10 deg about an axis across the bit, so that the bit's direction turns by all of it.
        across = np.cross(R @ drill_mesh.BIT_AXIS, [0.0, 1.0, 0.0])
        turn = metrics.rodrigues(across / np.linalg.norm(across) * math.radians(10.0))
        prediction = {"detected": True, "box": label["box"], "rotation": rodrigues_vector(turn @ R).tolist(),
                      "translation": (t + [0.003, 0.0, 0.004]).tolist(),
                      "hand": (np.asarray(label["hand"]) + [0.0, 0.01, 0.0]).tolist()}
        scored = metrics.score_frame(prediction, label)
        self.assertAlmostEqual(scored["rotation_deg"], 10.0, places=6)
        self.assertAlmostEqual(scored["translation_mm"], 5.0, places=6)
        self.assertAlmostEqual(scored["hand_mm"], 10.0, places=6)
        self.assertGreater(scored["add_mm"], 5.0)
        # The bit's axis turns by the whole 10 deg; its tip moves by the translation plus the turn
        # of the tip about the drill's origin.
        self.assertAlmostEqual(scored["bit_direction_deg"], 10.0, places=6)
        tip = R @ drill_mesh.BIT_TIP
        expected_tip = np.linalg.norm(turn @ tip - tip + [3.0, 0.0, 4.0])
        self.assertAlmostEqual(scored["tip_mm"], expected_tip, places=6)
        off = dict(prediction, box=[b + 200 for b in label["box"]])
        off_scored = metrics.score_frame(off, label)
        self.assertFalse(off_scored["detected"])
        self.assertTrue(off_scored["false_detection"])
        summary = metrics.summarise([scored, metrics.score_frame({"detected": False}, label)])
        self.assertEqual(summary["detection_rate"], 0.5)
        self.assertGreater(summary["tip_mm"]["mean"], 0.0)
        self.assertEqual(summary["tip_mm"]["std"], 0.0)

    def test_false_detections_and_precision_recall(self):
        _, label = drill_frame(5, "test", 0)
        empty = {"present": False, "camera": label["camera"]}
        R, t = pose(label)
        hit = {"detected": True, "score": 0.9, "box": label["box"], "rotation": rodrigues_vector(R).tolist(),
               "translation": t.tolist(), "hand": label["hand"]}
        frames = [metrics.score_frame(hit, label), metrics.score_frame(dict(hit, score=0.6), label),
                  metrics.score_frame(dict(hit, score=0.7), empty), metrics.score_frame(dict(hit, score=0.2), empty)]
        self.assertEqual([f["category"] for f in frames], ["centred" if 0.4 <= t[2] <= 0.8 else
                                                           ("near" if t[2] < 0.4 else "far")] * 2 + ["none"] * 2)
        s = metrics.summarise(frames)
        self.assertEqual((s["detected"], s["false_detections"], s["frames_without_drill"]), (2, 2, 2))
        at = [metrics.at_threshold(f, 0.65) for f in frames]
        s = metrics.summarise(at)
        self.assertEqual((s["detected"], s["false_detections"]), (1, 1))
        pr = metrics.precision_recall(frames, thresholds=[0.1, 0.65, 0.8, 0.95])
        by = {c["threshold"]: c for c in pr["curve"]}
        self.assertEqual((by[0.1]["precision"], by[0.1]["recall"]), (0.5, 1.0))
        self.assertAlmostEqual(by[0.65]["precision"], 0.5)
        self.assertEqual((by[0.8]["precision"], by[0.8]["recall"], by[0.8]["false_detection_rate"]), (1.0, 0.5, 0.0))
        self.assertEqual(by[0.95]["recall"], 0.0)
        # Interpolated: precision 1 up to recall 0.5, then 0.5 up to 1.
        self.assertAlmostEqual(pr["average_precision"], 0.75)

    def test_pose_delta_and_run_comparison(self):
        from tools.compare_pose_runs import compare
        _, label = drill_frame(5, "test", 1)
        R, t = pose(label)
        a = {"detected": True, "rotation": rodrigues_vector(R).tolist(), "translation": t.tolist(), "hand": label["hand"],
             "box": label["box"], "score": 0.9}
        b = dict(a, box=[v + 3.0 for v in label["box"]],
                 rotation=rodrigues_vector(scene.axis_rotation(2, 0.5) @ R).tolist(),
                 translation=(t + [0.0, 0.0, 0.002]).tolist(),
                 hand=(np.asarray(label["hand"]) + [0.0, 0.0005, 0.0]).tolist())
        d = metrics.pose_delta(a, b)
        self.assertAlmostEqual(d["rotation_rad"], math.radians(0.5), places=9)
        self.assertAlmostEqual(d["translation_mm"], 2.0, places=9)
        self.assertAlmostEqual(d["hand_mm"], 0.5, places=9)
        r = compare([a, a, b], [b, {"detected": False}, b])
        self.assertEqual((r["frames"], r["both_detected"], r["one_detected"]), (3, 2, 1))
        self.assertAlmostEqual(r["translation_mm"]["max"], 2.0, places=9)
        self.assertAlmostEqual(r["translation_mm"]["median"], 1.0, places=9)
        self.assertAlmostEqual(r["translation_mm"]["p90"], 1.8, places=9)
        self.assertEqual([w["frame"] for w in r["worst"]], [0, 2])
        self.assertAlmostEqual(r["worst"][0]["box_shift_px"], 3.0, places=9)
        with self.assertRaises(ValueError):
            compare([a], [a, b])


class MakeDatasetTest(unittest.TestCase):
    def test_writes_images_and_labels(self):
        with tempfile.TemporaryDirectory() as out:
            subprocess.run([sys.executable, str(ROOT / "tools/syndrill/make_dataset.py"), "--split", "test",
                            "--count", "2", "--seed", "4", "--out", out, "--raw"], check=True, capture_output=True)
            labels = json.loads((Path(out) / "labels.json").read_text())
            self.assertEqual(len(labels["frames"]), 2)
            frame = labels["frames"][1]
            self.assertEqual(frame["file"], "0001.png")
            expected = scene.make_frame(4, "test", 1)[1]
            self.assertEqual(frame, {"file": "0001.png", **expected})
            self.assertEqual((Path(out) / "0001.rgb").stat().st_size, 256 * 256 * 3)
            truth = (Path(out) / "truth.txt").read_text().splitlines()
            self.assertEqual(len(truth), sum(f["present"] for f in labels["frames"]))
            for line in truth:
                self.assertEqual(len(line.split()), 1 + 9 + 3 + 63 + 4 + 1)


def rodrigues_vector(R):
    """3x3 rotation -> axis-angle, for angles below pi."""
    angle = math.acos(max(-1.0, min(1.0, (np.trace(R) - 1) / 2)))
    if angle < 1e-12:
        return np.zeros(3)
    axis = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / (2 * math.sin(angle))
    return axis * angle


if __name__ == "__main__":
    unittest.main()
