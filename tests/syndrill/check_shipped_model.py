#!/usr/bin/env python3
"""The shipped model finds the drill through the C++ CLI on freshly rendered frames.

  check_shipped_model.py --egopose EGOPOSE --egp models/egopose_syndrill.egp [--frames 8]

Renders --frames test-split frames with a seed no other run uses, runs `egopose estimate --json`
on each (tools/evaluate_syndrill.py) and fails unless the detection rate and the median errors
meet the bounds below: loose versions of the accuracy the README reports (93 % detection, medians
33 mm and 24 deg on 500 frames), so that a broken export,
converter, pre-processing or decoder shows up as a failure.
"""
import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SEED = 9001
MIN_DETECTION_RATE = 0.75
MAX_MEDIAN_TRANSLATION_MM = 80.0
MAX_MEDIAN_ROTATION_DEG = 40.0


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--egopose", required=True)
    p.add_argument("--egp", required=True)
    p.add_argument("--frames", type=int, default=12)
    args = p.parse_args()
    if not Path(args.egp).is_file():
        print(f"FAIL: the shipped model {args.egp} is missing", file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([sys.executable, str(ROOT / "tools/syndrill/make_dataset.py"), "--split", "test", "--count",
                        str(args.frames), "--seed", str(SEED), "--out", tmp], check=True, stdout=subprocess.DEVNULL)
        out = Path(tmp) / "result.json"
        subprocess.run([sys.executable, str(ROOT / "tools/evaluate_syndrill.py"), "--data", tmp, "--egp", args.egp,
                        "--egopose", args.egopose, "--out", str(out)], check=True)
        summary = json.loads(out.read_text())["summary"]
    failures = []
    if summary["detection_rate"] < MIN_DETECTION_RATE:
        failures.append(f"detection rate {summary['detection_rate']:.2f} < {MIN_DETECTION_RATE}")
    translation, rotation = summary["translation_mm"]["median"], summary["rotation_deg"]["median"]
    if translation is None or translation > MAX_MEDIAN_TRANSLATION_MM:
        failures.append(f"median translation error {translation} mm > {MAX_MEDIAN_TRANSLATION_MM}")
    if rotation is None or rotation > MAX_MEDIAN_ROTATION_DEG:
        failures.append(f"median rotation error {rotation} deg > {MAX_MEDIAN_ROTATION_DEG}")
    for failure in failures:
        print("FAIL:", failure, file=sys.stderr)
    print("shipped model check:", "FAILED" if failures else "passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
