"""The paper's pose metrics for one frame, from plain numbers (no network code here).

ADD: mean distance between the drill's model vertices under the predicted and the true pose (mm).
Rotation error: the geodesic angle of R_pred R_true^T (degrees). Translation error: |t_pred - t_true|
(mm). Hand error: mean joint distance (mm). A detection counts when its box has IoU >= 0.5 with
the true box.
"""
import numpy as np

from . import drill_mesh

DETECTION_IOU = 0.5


def box_iou(a, b):
    x1, y1 = max(a[0], b[0]), max(a[1], b[1])
    x2, y2 = min(a[2], b[2]), min(a[3], b[3])
    inter = max(0.0, x2 - x1) * max(0.0, y2 - y1)
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0


def rotation_error_deg(R_pred, R_true):
    cos = (np.trace(R_pred @ R_true.T) - 1.0) / 2.0
    return float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))


def add_mm(R_pred, t_pred_m, R_true, t_true_m, points_mm=None):
    p = drill_mesh.metric_points() if points_mm is None else points_mm
    a = p @ R_pred.T + 1000.0 * np.asarray(t_pred_m)
    b = p @ R_true.T + 1000.0 * np.asarray(t_true_m)
    return float(np.linalg.norm(a - b, axis=1).mean())


def rodrigues(vector):
    """Axis-angle (radians) -> 3x3 rotation matrix."""
    v = np.asarray(vector, dtype=np.float64)
    theta = np.linalg.norm(v)
    if theta < 1e-12:
        return np.eye(3)
    k = v / theta
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(theta) * K + (1 - np.cos(theta)) * (K @ K)


def translation_mm(t_a_m, t_b_m):
    return float(1000.0 * np.linalg.norm(np.asarray(t_a_m) - np.asarray(t_b_m)))


def hand_mm(hand_a_m, hand_b_m):
    """Mean joint distance of two 21x3 hands in metres, in mm."""
    return float(1000.0 * np.linalg.norm(np.asarray(hand_a_m) - np.asarray(hand_b_m), axis=1).mean())


def score_frame(prediction, label):
    """prediction: {detected, box, rotation (Rodrigues rad), translation (m), hand (21x3 m)};
    label: a labels.json entry. Returns the frame's errors (None where not detected)."""
    if not prediction.get("detected"):
        return {"detected": False, "iou": 0.0}
    R_true, t_true = np.asarray(label["R"]).reshape(3, 3), np.asarray(label["t"])
    R_pred, t_pred = rodrigues(prediction["rotation"]), np.asarray(prediction["translation"])
    iou = box_iou(prediction["box"], label["box"])
    return {
        "detected": bool(iou >= DETECTION_IOU),
        "iou": iou,
        "add_mm": add_mm(R_pred, t_pred, R_true, t_true),
        "rotation_deg": rotation_error_deg(R_pred, R_true),
        "translation_mm": translation_mm(t_pred, t_true),
        "hand_mm": hand_mm(prediction["hand"], label["hand"]),
    }


def pose_delta(a, b):
    """How far two predictions of one frame are apart (e.g. fp16 against fp32 arithmetic): the angle
    between their rotations (radians), their translations (mm) and their hands (mean joint, mm)."""
    R_a, R_b = rodrigues(a["rotation"]), rodrigues(b["rotation"])
    return {
        "rotation_rad": float(np.radians(rotation_error_deg(R_a, R_b))),
        "translation_mm": translation_mm(a["translation"], b["translation"]),
        "hand_mm": hand_mm(a["hand"], b["hand"]),
    }


def summarise(frames):
    """Detection rate over all frames; error means and medians over the frames detected (IoU >= 0.5)."""
    detected = [f for f in frames if f["detected"]]
    out = {"frames": len(frames), "detected": len(detected),
           "detection_rate": len(detected) / len(frames) if frames else 0.0}
    for key in ("add_mm", "rotation_deg", "translation_mm", "hand_mm"):
        values = np.array([f[key] for f in detected])
        out[key] = {"mean": float(values.mean()) if len(values) else None,
                    "median": float(np.median(values)) if len(values) else None}
    return out
