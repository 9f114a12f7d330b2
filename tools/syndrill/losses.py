"""The losses, EfficientPose-style: focal classification, smooth-L1 box, rotation through the
transformed model points, translation as centre offset + depth, and hand joints.

Each regression loss averages over the positive anchors of the batch; the classification loss
sums over non-ignored anchors and divides by the number of positives, as in RetinaNet.
"""
import math

import torch

FOCAL_ALPHA, FOCAL_GAMMA = 0.25, 2.0
BOX_BETA = 1.0 / 9.0          # smooth-L1 sigma 3, as keras-retinanet / EfficientPose
ROTATION_MM_PER_UNIT = 50.0   # mean point distance of 50 mm -> loss 1
DEPTH_UNIT_M = 0.05           # tz error of 5 cm -> 1 unit of smooth-L1
HAND_UNIT_M = 0.05
ROTATION_VECTOR_UNIT = 0.2    # rad
WEIGHTS = {"class": 1.0, "box": 1.0, "rotation": 1.0, "rotation_vector": 0.1, "translation": 1.0, "hand": 1.0}


def rodrigues(vectors):
    """(N, 3) axis-angle (radians) -> (N, 3, 3) rotation matrices, differentiable at 0."""
    theta = vectors.norm(dim=1, keepdim=True).clamp_min(1e-8)
    k = vectors / theta
    zero = torch.zeros_like(k[:, 0])
    K = torch.stack([zero, -k[:, 2], k[:, 1], k[:, 2], zero, -k[:, 0], -k[:, 1], k[:, 0], zero], dim=1).view(-1, 3, 3)
    s, c = torch.sin(theta)[:, :, None], torch.cos(theta)[:, :, None]
    eye = torch.eye(3, dtype=vectors.dtype).expand_as(K)
    return eye + s * K + (1 - c) * (K @ K)


def focal_loss(logits, state):
    """logits (B, N) before the sigmoid; state (B, N) 1/0/-1. The cross-entropy comes from the
    logits, so an anchor whose score rounds to 0 or 1 still gets its gradient."""
    positive = (state == 1).float()
    valid = (state >= 0).float()
    p = torch.sigmoid(logits)
    pt = torch.where(positive > 0, p, 1 - p)
    alpha = torch.where(positive > 0, torch.full_like(p, FOCAL_ALPHA), torch.full_like(p, 1 - FOCAL_ALPHA))
    cross_entropy = torch.nn.functional.binary_cross_entropy_with_logits(logits, positive, reduction="none")
    loss = alpha * (1 - pt) ** FOCAL_GAMMA * cross_entropy
    return (loss * valid).sum() / positive.sum().clamp_min(1.0)


def smooth_l1(diff, beta):
    a = diff.abs()
    return torch.where(a < beta, 0.5 * a * a / beta, a - 0.5 * beta)


def mean_over_positives(per_anchor):
    """The mean over the positive anchors; 0 (not NaN) for a batch without any, which a batch of
    frames without a drill is."""
    return per_anchor.sum() / max(1, per_anchor.shape[0])


def pose_losses(outputs, batch, points_mm):
    """outputs: the network's (features, regression, classification logits, rotation, translation,
    hand), the logits from `model.classifier.emit_logits = True`;
    batch: dict of tensors from the data loader (see train.py). Returns a dict of scalar losses."""
    _, regression, class_logits, rotation, translation, hand = outputs
    state = batch["state"]
    pos_b, pos_a = torch.nonzero(state == 1, as_tuple=True)
    losses = {"class": focal_loss(class_logits[..., 0], state)}
    losses["box"] = mean_over_positives(smooth_l1(regression[pos_b, pos_a] - batch["box_targets"][pos_b, pos_a],
                                                  BOX_BETA).sum(1))
    R_pred = rodrigues(math.pi * rotation[pos_b, pos_a])
    R_true = batch["R"][pos_b]
    diff = (R_pred - R_true) @ points_mm.T  # (P, 3, V)
    losses["rotation"] = mean_over_positives(diff.norm(dim=1).mean(1)) / ROTATION_MM_PER_UNIT
    # The point loss is periodic in the axis-angle (r and r + 2 pi r/|r| are one rotation); a
    # small direct term on the principal-branch vector (the pose range stays far from pi) adds a
    # signal that is not. (Added at step 838 of the shipped run, when the rotation had stalled
    # near the range's mean; the predictions were on the principal branch all along.)
    direct = smooth_l1((math.pi * rotation[pos_b, pos_a] - batch["rvec"][pos_b]) / ROTATION_VECTOR_UNIT, BOX_BETA)
    losses["rotation_vector"] = mean_over_positives(direct.sum(1))
    t_pred, t_true = translation[pos_b, pos_a], batch["translation_targets"][pos_b, pos_a]
    xy = smooth_l1(t_pred[:, :2] - t_true[:, :2], BOX_BETA).sum(1)
    z = smooth_l1((t_pred[:, 2] - t_true[:, 2]) / DEPTH_UNIT_M, BOX_BETA)
    losses["translation"] = mean_over_positives(xy + z)
    h_pred = hand[pos_b, pos_a].view(-1, 21, 3)
    losses["hand"] = mean_over_positives(smooth_l1((h_pred - batch["hand"][pos_b]) / HAND_UNIT_M, BOX_BETA).sum(2).mean(1))
    losses["total"] = sum(WEIGHTS[k] * losses[k] for k in WEIGHTS)
    return losses
