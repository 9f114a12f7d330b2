"""The moving demo sequence: 896 x 504 frames at the HoloLens 2 PV camera (30 fps), the drill
(with its gripping hand) travelling along a Lissajous path that takes it off-centre, out of the
view and back, turning smoothly within the training pose range. The background and the hand's
grip are fixed for the sequence (one scene), the sensor noise varies per frame.
"""
import numpy as np

from . import hand as hm
from . import scene

HOLOLENS2_PV = {"fx": 687.7084133264314, "fy": 688.8967461985196, "cx": 435.87585657815976,
                "cy": 242.48218786961218, "width": 896, "height": 504}
FPS = 30.0


def sequence_pose(f):
    """Pose at frame f: centre pixel (u, v), depth and angles, all smooth in time."""
    t = f / FPS
    camera = HOLOLENS2_PV
    u = camera["width"] / 2 + 560.0 * np.sin(2.1 * t)  # past the edges: leaves and re-enters the view (3 s period)
    v = camera["height"] / 2 + 120.0 * np.sin(1.1 * t + 0.5)
    z = 0.6 + 0.12 * np.sin(1.4 * t + 1.0)
    R = scene.pose_rotation(0.8 * scene.YAW_DEG * np.sin(0.9 * t), 0.8 * scene.PITCH_DEG * np.sin(1.3 * t + 0.3),
                            0.8 * scene.ROLL_DEG * np.sin(0.6 * t + 1.2))
    T = np.array([(u - camera["cx"]) * z / camera["fx"], (v - camera["cy"]) * z / camera["fy"], z])
    return R, T


def make_sequence_frame(seed, index, count):
    """Frame `index` of the sequence for `seed` (count is accepted for symmetry; the path does not
    depend on it): (image RGB uint8 504x896x3, label)."""
    del count
    grip = hm.grip_joints(scene.frame_rng(seed, "sequence", 0))
    R, t = sequence_pose(index)
    # One fixed scene: the same generator state for background, palette and lighting every frame;
    # the sensor noise comes from the frame's own stream.
    rng = scene.frame_rng(seed, "sequence", 1)
    image, label = scene.render_frame(rng, R, t, HOLOLENS2_PV, hand_joints_model=grip,
                                      noise_rng=scene.frame_rng(seed, "sequence", 2 + index))
    # The drill leaves the view only partly (its origin outside, a part still in the image): the
    # demo scores those frames by this fraction, as the evaluation does.
    label["visible_fraction"] = scene.visible_fraction(label["box"], label["full_box"])
    return image, label
