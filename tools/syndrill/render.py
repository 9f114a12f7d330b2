"""Painter's-algorithm renderer for the drill and hand (OpenCV polygon fills, flat Lambert shading).

Pixel coordinates follow the network's convention: pixel i covers [i, i + 1), so a point projected
to u = fx * X / Z + cx is drawn at OpenCV's pixel-centre coordinate u - 0.5. With that, an image
resized by s maps every label coordinate to u * s exactly, which is how the runtime decodes.
Faces facing away are culled; the rest, the hand's bones and palm, are drawn far to near.
"""
import cv2
import numpy as np

from . import drill_mesh as dm
from . import hand as hm

SUBPIXEL_BITS = 4
_FACE_INDEX, _FACE_LENGTHS = dm.face_arrays()
# Centroid weights over the padded index (padding repeats the last vertex: weight it 0).
_FACE_WEIGHTS = (np.arange(_FACE_INDEX.shape[1])[None, :] < _FACE_LENGTHS[:, None]) / _FACE_LENGTHS[:, None]
FOREARM_LENGTH = 160.0  # mm beyond the wrist
FOREARM_RADIUS = 28.0
FINGER_RADIUS = 8.5
SKIN_TONES = np.array([[224, 172, 140], [198, 134, 96], [141, 85, 54], [240, 200, 170], [120, 170, 230]])  # incl. blue glove


def project(points_cam, camera):
    """(N, 3) camera-frame points (any unit) -> (N, 2) pixels, network convention."""
    z = points_cam[:, 2:3]
    return np.concatenate([camera["fx"] * points_cam[:, :1] / z + camera["cx"],
                           camera["fy"] * points_cam[:, 1:2] / z + camera["cy"]], axis=1)


def _cv_points(pixels):
    return np.round((pixels - 0.5) * (1 << SUBPIXEL_BITS)).astype(np.int32)


def _shade(colour, normal, light, ambient):
    lambert = max(0.0, -float(normal[0] * light[0] + normal[1] * light[1] + normal[2] * light[2]))
    k = ambient + (1.0 - ambient) * lambert
    return tuple(min(255.0, float(c) * k) for c in colour)


def drill_primitives(R, t_mm, camera, palette, light, ambient):
    """Visible drill faces as (depth, kind, points, colour)."""
    cam = dm.VERTICES @ R.T + t_mm
    pixels = project(cam, camera)
    p = cam[_FACE_INDEX]  # (F, K, 3)
    normals = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    normals /= np.linalg.norm(normals, axis=1, keepdims=True) + 1e-12
    centroids = (p * _FACE_WEIGHTS[:, :, None]).sum(axis=1)
    facing = np.einsum("ij,ij->i", normals, centroids) < 0
    out = []
    for k in np.nonzero(facing)[0]:
        face = dm.FACES[k]
        colour = _shade(palette[dm.PARTS[k]], normals[k], light, ambient)
        out.append((centroids[k, 2], "poly", pixels[face], colour))
    return out


def hand_primitives(joints_cam, camera, skin, light, ambient):
    """Bones (split in two for sorting), palm and forearm as (depth, kind, data, colour)."""
    out = []
    f = 0.5 * (camera["fx"] + camera["fy"])
    elbow_dir = joints_cam[0] - joints_cam[9]
    elbow_dir /= np.linalg.norm(elbow_dir) + 1e-9
    segments = [(joints_cam[0] + 20.0 * elbow_dir, joints_cam[0] + FOREARM_LENGTH * elbow_dir, FOREARM_RADIUS)]
    for a, b in hm.BONES:
        radius = FINGER_RADIUS * (1.6 if a == 0 else 1.0)
        mid = 0.5 * (joints_cam[a] + joints_cam[b])
        segments += [(joints_cam[a], mid, radius), (mid, joints_cam[b], radius)]
    for a, b, radius in segments:
        if a[2] <= 10.0 or b[2] <= 10.0:
            continue
        depth = 0.5 * (a[2] + b[2])
        axis = b - a
        # Shade a bone as a cylinder seen side-on: the normal facing the camera, tilted by its axis.
        normal = -np.array([0.0, 0.0, 1.0]) - 0.3 * axis / (np.linalg.norm(axis) + 1e-9)
        normal /= np.linalg.norm(normal)
        width = max(1, int(round(2 * radius * f / depth)))
        out.append((depth, "line", project(np.stack([a, b]), camera), _shade(skin, normal, light, ambient), width))
    palm = joints_cam[list(hm.PALM)]
    if (palm[:, 2] > 10.0).all():
        normal = np.cross(palm[2] - palm[0], palm[5] - palm[0])
        normal /= np.linalg.norm(normal) + 1e-9
        if normal[2] > 0:
            normal = -normal
        hull = cv2.convexHull(project(palm, camera).astype(np.float32))[:, 0]
        out.append((palm[:, 2].mean() + 5.0, "poly", hull, _shade(skin, normal, light, ambient)))
    return out


def draw(image, primitives):
    """Paint `primitives` onto `image` (H, W, 3 uint8) far to near."""
    for item in sorted(primitives, key=lambda p: -p[0]):
        kind, data, colour = item[1], item[2], item[3]
        if kind == "poly":
            cv2.fillConvexPoly(image, _cv_points(data), colour, cv2.LINE_AA, SUBPIXEL_BITS)
        else:
            a, b = _cv_points(data)
            cv2.line(image, tuple(int(v) for v in a), tuple(int(v) for v in b), colour, item[4], cv2.LINE_AA,
                     SUBPIXEL_BITS)
    return image
