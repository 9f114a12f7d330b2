"""A right hand of 21 joints gripping the drill's handle, in the drill's model frame (mm).

Joint order as in the HMD-EgoPose labels: 0 wrist; 1-4 thumb (CMC, MCP, IP, tip); 5-8 index,
9-12 middle, 13-16 ring, 17-20 little (MCP, PIP, DIP, tip). The four fingers curl around the
grip at stacked heights (index on top, at the trigger): their joints lie on a circle around the
handle's axis, starting behind the grip on the drill's right side and wrapping over the front
to its left. The wrist sits behind and below the knuckles, the thumb wraps the grip's left side
near the top. Per-frame variation: hand size, grip height, curl, wrist direction, joint noise.
"""
import numpy as np

from . import drill_mesh as dm

JOINTS = 21
# Phalanx lengths (mm) per finger: proximal, middle, distal.
FINGER_BONES = {
    "index": (40.0, 24.0, 20.0),
    "middle": (44.0, 28.0, 22.0),
    "ring": (41.0, 27.0, 21.0),
    "little": (33.0, 20.0, 18.0),
}
FINGER_ORDER = ("index", "middle", "ring", "little")
FINGER_SPACING = 21.0  # mm between finger rows along the grip
PALM_LENGTH = 85.0     # wrist to the middle finger's MCP
# Bones to draw: (joint a, joint b) pairs, wrist to each finger's MCP plus the finger chains.
BONES = [(0, 1), (1, 2), (2, 3), (3, 4)] + [
    pair for base in (5, 9, 13, 17) for pair in ((0, base), (base, base + 1), (base + 1, base + 2), (base + 2, base + 3))]
PALM = (0, 1, 5, 9, 13, 17)  # joints whose hull is the palm


def _around_grip(angle, radius, y):
    """A point at `angle` around the handle axis: 0 = behind the grip (-z), pi/2 = the drill's right (+x)."""
    return np.array([dm.HANDLE_AXIS_X + radius * np.sin(angle), y, dm.HANDLE_AXIS_Z - radius * np.cos(angle)])


def _chord_step(length, radius):
    """The angle a bone of `length` spans as a chord of a circle of `radius`."""
    return 2.0 * np.arcsin(min(0.99, length / (2.0 * radius)))


def grip_joints(rng):
    """(21, 3) joints in mm, model frame, with this frame's variation drawn from `rng`."""
    size = rng.uniform(0.9, 1.1)
    radius = 0.5 * (dm.HANDLE_HALF_X + dm.HANDLE_HALF_Z) + 9.0 * size  # finger centre line off the surface
    top = dm.HANDLE_TOP_Y + rng.uniform(8.0, 18.0)
    start = rng.uniform(0.45, 0.75)      # the knuckles' angle round the grip
    curl = rng.uniform(0.85, 1.1)        # how tightly the fingers close
    joints = np.zeros((JOINTS, 3))
    for f, name in enumerate(FINGER_ORDER):
        y = top + f * FINGER_SPACING * size
        angle = start + rng.normal(0, 0.05)
        base = 5 + 4 * f
        joints[base] = _around_grip(angle, radius + 6.0, y)  # knuckles stand off a little
        for k, bone in enumerate(FINGER_BONES[name]):
            angle += curl * _chord_step(bone * size, radius)
            joints[base + k + 1] = _around_grip(angle, radius, y)
    # Wrist: behind and below the middle finger's knuckle.
    direction = np.array([0.35, 0.45, -0.82]) + rng.normal(0, 0.08, 3)
    direction /= np.linalg.norm(direction)
    joints[0] = joints[9] + PALM_LENGTH * size * direction
    # Thumb: from the base of the palm up the grip's left side, tip near the top of the grip.
    thumb_y = dm.HANDLE_TOP_Y + rng.uniform(-2.0, 8.0)
    for k, angle in enumerate((-0.6, -1.2, -1.75)):
        joints[2 + k] = _around_grip(angle + rng.normal(0, 0.08), radius + 2.0, thumb_y + (2 - k) * 8.0 * size)
    joints[1] = joints[0] + 0.45 * (joints[2] - joints[0]) + size * np.array([-8.0, 6.0, 0.0])  # CMC
    return joints + rng.normal(0, 1.5, joints.shape)
