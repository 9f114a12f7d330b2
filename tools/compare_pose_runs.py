#!/usr/bin/env python3
"""Two runs of tools/evaluate_syndrill.py --out on the same frames, pose by pose.

  /usr/bin/python3 tools/compare_pose_runs.py A.json B.json

For the frames both runs detect (the runtime's score threshold, not IoU), prints the median, 90th
percentile and maximum of the rotation angle between the two poses (radians), of their
translation difference (mm) and of their hands' mean joint distance (mm), how many frames only
one of them detects, and the frames they disagree on most: both scores, how far the boxes moved
(px) and each run's translation error against the labels (when the runs were scored). Made for
fp16 against fp32 arithmetic on the same model (the runtime issue's pose deltas).
"""
import json
import sys
from pathlib import Path

if __package__ in (None, ""):
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from tools.syndrill import metrics  # noqa: E402


WORST_FRAMES = 3


def compare(a, b):
    """a, b: the "predictions" lists of two runs, frame by frame."""
    if len(a) != len(b):
        raise ValueError(f"the runs cover {len(a)} and {len(b)} frames")
    both = [i for i, (p, q) in enumerate(zip(a, b)) if p.get("detected") and q.get("detected")]
    deltas = {i: metrics.pose_delta(a[i], b[i]) for i in both}
    out = {"frames": len(a), "both_detected": len(both),
           "one_detected": sum(1 for p, q in zip(a, b) if bool(p.get("detected")) != bool(q.get("detected")))}
    for key in ("rotation_rad", "translation_mm", "hand_mm"):
        values = [d[key] for d in deltas.values()]
        out[key] = ({"median": float(np.median(values)), "p90": float(np.percentile(values, 90)), "max": max(values)}
                    if values else {"median": None, "p90": None, "max": None})
    worst = sorted(both, key=lambda i: deltas[i]["translation_mm"], reverse=True)[:WORST_FRAMES]
    out["worst"] = [dict(deltas[i], frame=i, score_a=a[i].get("score"), score_b=b[i].get("score"),
                         box_shift_px=max(abs(x - y) for x, y in zip(a[i]["box"], b[i]["box"]))) for i in worst]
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
        return "n/a" if v["median"] is None else f"{v['median']:.{digits}f} / {v['p90']:.{digits}f} / {v['max']:.{digits}f} {unit}"
    print(f"{r['frames']} frames, {r['both_detected']} detected by both, {r['one_detected']} by one only; "
          f"median / p90 / max: rotation {cell('rotation_rad', 'rad', 5)}, translation {cell('translation_mm', 'mm', 3)}, "
          f"hand {cell('hand_mm', 'mm', 3)}")
    for w in r["worst"]:
        errors = [run["frames"][w["frame"]].get("translation_mm") if "frames" in run else None for run in runs]
        error_text = " / ".join("n/a" if e is None else f"{e:.1f}" for e in errors)
        print(f"  frame {w['frame']}: rotation {w['rotation_rad']:.4f} rad, translation {w['translation_mm']:.2f} mm, "
              f"hand {w['hand_mm']:.2f} mm apart; scores {w['score_a']:.4f} / {w['score_b']:.4f}, box moved "
              f"{w['box_shift_px']:.1f} px; translation error {error_text} mm")
    print(json.dumps(r))
    return 0


if __name__ == "__main__":
    sys.exit(main())
