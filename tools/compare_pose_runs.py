#!/usr/bin/env python3
"""Two runs of tools/evaluate_syndrill.py --out on the same frames, pose by pose.

  /usr/bin/python3 tools/compare_pose_runs.py A.json B.json

For the frames both runs detect (the runtime's score threshold, not IoU), prints the median and
maximum of the rotation angle between the two poses (radians), of their translation difference
(mm) and of their hands' mean joint distance (mm), and how many frames only one of them detects.
Made for fp16 against fp32 arithmetic on the same model (the runtime issue's pose deltas).
"""
import json
import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from tools.syndrill import metrics  # noqa: E402


def compare(a, b):
    """a, b: the "predictions" lists of two runs, frame by frame."""
    if len(a) != len(b):
        raise ValueError(f"the runs cover {len(a)} and {len(b)} frames")
    deltas = [metrics.pose_delta(p, q) for p, q in zip(a, b) if p.get("detected") and q.get("detected")]
    out = {"frames": len(a), "both_detected": len(deltas),
           "one_detected": sum(1 for p, q in zip(a, b) if bool(p.get("detected")) != bool(q.get("detected")))}
    for key in ("rotation_rad", "translation_mm", "hand_mm"):
        values = [d[key] for d in deltas]
        out[key] = {"median": float(np.median(values)) if values else None, "max": max(values) if values else None}
    return out


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 2:
        print(__doc__.strip().split("\n\n")[1].strip(), file=sys.stderr)
        return 2
    runs = [json.loads(Path(p).read_text()) for p in argv]
    r = compare(runs[0]["predictions"], runs[1]["predictions"])

    def cell(key, unit, digits):
        v = r[key]
        return "n/a" if v["median"] is None else f"{v['median']:.{digits}f} / {v['max']:.{digits}f} {unit}"
    print(f"{r['frames']} frames, {r['both_detected']} detected by both, {r['one_detected']} by one only; "
          f"median / max: rotation {cell('rotation_rad', 'rad', 5)}, translation {cell('translation_mm', 'mm', 3)}, "
          f"hand {cell('hand_mm', 'mm', 3)}")
    print(json.dumps(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
