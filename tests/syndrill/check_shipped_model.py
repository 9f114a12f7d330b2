#!/usr/bin/env python3
"""The shipped model finds the drill, and reports none where there is none, through the C++ CLI on
freshly rendered frames.

  check_shipped_model.py --egopose EGOPOSE --egp models/egopose_syndrill.egp [--frames 40]

Renders --frames test-split frames with a seed no other run uses (a mix of drills in view, drills
cut by the border and frames without a drill), runs `egopose estimate --json` on each
(tools/evaluate_syndrill.py, at the engine's default threshold) and fails unless each category
meets the bounds below: loose versions of what docs/syndrill.md reports on 600 frames, so that
a broken export, converter, pre-processing, decoder or threshold shows up as a failure.
"""
import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
from tests.syndrill.check_report import report  # noqa: E402

SEED = 9001
IN_VIEW = {"min_detection_rate": 0.8, "max_median_translation_mm": 40.0, "max_median_rotation_deg": 25.0,
           "max_median_hand_mm": 40.0}
CUT_MIN_DETECTION_RATE = 0.6
MAX_FALSE_DETECTION_RATE = 0.1
MIN_FRAMES = {"in_view": 8, "cut": 3, "none": 6}


def check(summary):
    failures = []
    for category, least in MIN_FRAMES.items():
        s = summary.get(category)
        count = 0 if s is None else (s["frames_without_drill"] if category == "none" else s["frames_with_drill"])
        if count < least:
            failures.append(f"only {count} '{category}' frames rendered (need {least}): raise --frames")
    if failures:
        return failures
    view = summary["in_view"]
    if view["detection_rate"] < IN_VIEW["min_detection_rate"]:
        failures.append(f"drills in view: detection rate {view['detection_rate']:.2f} < {IN_VIEW['min_detection_rate']}")
    for key, bound in (("translation_mm", "max_median_translation_mm"), ("rotation_deg", "max_median_rotation_deg"),
                       ("hand_mm", "max_median_hand_mm")):
        median = view[key]["median"]
        if median is None or median > IN_VIEW[bound]:
            failures.append(f"drills in view: median {key} {median} > {IN_VIEW[bound]}")
    cut = summary["cut"]
    if cut["detection_rate"] < CUT_MIN_DETECTION_RATE:
        failures.append(f"drills cut by the border: detection rate {cut['detection_rate']:.2f} < {CUT_MIN_DETECTION_RATE}")
    none = summary["none"]
    if none["false_detection_rate"] > MAX_FALSE_DETECTION_RATE:
        failures.append(f"frames without a drill: {none['false_detections']} of {none['frames_without_drill']} "
                        f"report one (> {MAX_FALSE_DETECTION_RATE:.0%})")
    return failures


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--egopose", required=True)
    p.add_argument("--egp", required=True)
    p.add_argument("--frames", type=int, default=40)
    args = p.parse_args()
    if not Path(args.egp).is_file():
        print(f"FAIL: the shipped model {args.egp} is missing", file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, str(ROOT / "tools/syndrill/make_dataset.py"), "--split", "test", "--count",
                        str(args.frames), "--seed", str(SEED), "--out", tmp], check=True, stdout=subprocess.DEVNULL)
        out = Path(tmp) / "result.json"
        # At the engine's own default threshold (evaluate_syndrill.py's default), what a CLI user gets.
        subprocess.run([sys.executable, str(ROOT / "tools/evaluate_syndrill.py"), "--data", tmp, "--egp", args.egp,
                        "--egopose", args.egopose, "--out", str(out)], check=True)
        summary = json.loads(out.read_text())["summary"]
    failures = check(summary)
    return report(failures, "shipped model check")


if __name__ == "__main__":
    sys.exit(main())
