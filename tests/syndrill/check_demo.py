#!/usr/bin/env python3
"""The demo, as a user first runs it: `egopose demo --sequence` with the shipped model on the
rendered 896 x 504 sequence, and what its summary counts.

  check_demo.py --egopose EGOPOSE --egp models/egopose_syndrill.egp

Renders the demo's own sequence (tools/syndrill/make_dataset.py --split sequence, seed 3, 90
frames, as tools/make_default_model.sh does), runs the demo on it and fails unless, for each
pass (tracking on and off), the summary's counts add up and agree with the per-frame lines (a
detection is marked "(false)" exactly when its box IoU is below 0.5, and the summary counts those
marks), and the tracking-on pass meets loose bounds: what docs/syndrill.md reports, with room, so
that a broken model, tracker, decoder or count shows up as a failure.
"""
import argparse
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
from tests.syndrill.check_report import report  # noqa: E402

FRAMES = 90
SEED = 3
DETECTION_IOU = 0.5
# Tracking on: at least this many of the in-view frames detected, at most this many false
# detections over the whole sequence, and this median translation error over the detections.
MIN_DETECTED_IN_VIEW = 45
MAX_FALSE_DETECTIONS = 2
MAX_MEDIAN_TRANSLATION_MM = 40.0

FRAME = re.compile(r"^frame +(\d+) +(in view|away) +(\d+) %  (no detection|score .*IoU ([0-9.]+)( \(false\))?)")
SUMMARY = re.compile(
    r"^summary \(tracking (on|off)\): (\d+) frames, drill in view in (\d+), detected in (\d+) of those \((\d+) missed\); "
    r"away \(origin outside the frame, [0-9]+-[0-9]+ % of its box inside\) in (\d+), the drill found on (\d+) of those; "
    r"false detections \(box IoU < 0\.5 with the drill's\) on (\d+) of the (\d+) frames; median error over the "
    r"detections in view: rotation ([0-9.na]+) deg, translation ([0-9.na]+) mm, hand ([0-9.na]+) mm")


def check_pass(frames, summary):
    """frames: the per-frame matches of one pass; summary: its summary match."""
    failures = []
    tracking = summary.group(1)
    total, in_view, detected, missed, away, found_away, false, counted = (int(summary.group(i)) for i in range(2, 10))
    if not total == counted == len(frames) == FRAMES:
        failures.append(f"tracking {tracking}: {len(frames)} frame lines, summary says {total} and {counted}")
    if in_view + away != total or detected + missed != in_view or found_away > away:
        failures.append(f"tracking {tracking}: the counts do not add up: {summary.group(0)}")
    lines_in_view = sum(f.group(2) == "in view" for f in frames)
    marked_false = sum(f.group(6) is not None for f in frames)
    on_drill = [f for f in frames if f.group(5) is not None and f.group(6) is None]
    if lines_in_view != in_view:
        failures.append(f"tracking {tracking}: {lines_in_view} frames marked in view, summary says {in_view}")
    if marked_false != false:
        failures.append(f"tracking {tracking}: {marked_false} detections marked false, summary says {false}")
    for f in frames:
        if f.group(5) is not None and (float(f.group(5)) < DETECTION_IOU) != (f.group(6) is not None):
            failures.append(f"tracking {tracking}: frame {f.group(1)}: IoU {f.group(5)} marked wrongly: {f.group(0)}")
    if sum(f.group(2) == "in view" for f in on_drill) != detected or sum(f.group(2) == "away" for f in on_drill) != found_away:
        failures.append(f"tracking {tracking}: the detections on the drill per frame differ from the summary's")
    return failures


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--egopose", required=True)
    p.add_argument("--egp", required=True)
    args = p.parse_args()
    if not Path(args.egp).is_file():
        print(f"FAIL: the shipped model {args.egp} is missing", file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        sequence, models = Path(tmp) / "sequence", Path(tmp) / "models"
        models.mkdir()
        shutil.copy(args.egp, models / "egopose_syndrill.egp")
        subprocess.run([sys.executable, str(ROOT / "tools/syndrill/make_dataset.py"), "--split", "sequence", "--count",
                        str(FRAMES), "--seed", str(SEED), "--raw", "--out", str(sequence)], check=True,
                       stdout=subprocess.DEVNULL)
        run = subprocess.run([args.egopose, "demo", "--model-dir", str(models), "--sequence", str(sequence), "--frames",
                              str(FRAMES), "--threads", "1"], capture_output=True, text=True)
    if run.returncode != 0:
        return report([f"egopose demo exited with {run.returncode}: {run.stderr.strip()}"], "demo check")
    print(run.stdout)
    failures, frames, summaries = [], [], {}
    for line in run.stdout.splitlines():
        if line.startswith("frame "):
            m = FRAME.match(line)
            if not m:
                failures.append(f"a frame line in an unknown form: {line}")
            frames.append(m)
        elif line.startswith("summary "):
            m = SUMMARY.match(line)
            if not m:
                return report(failures + [f"a summary line in an unknown form: {line}"], "demo check")
            summaries[m.group(1)] = (frames, m)
            frames = []
    if set(summaries) != {"on", "off"}:
        return report(failures + [f"expected a summary with tracking on and off, got {sorted(summaries)}"], "demo check")
    if failures:
        return report(failures, "demo check")
    for frame_lines, summary in summaries.values():
        failures += check_pass(frame_lines, summary)
    on = summaries["on"][1]
    if int(on.group(4)) < MIN_DETECTED_IN_VIEW:
        failures.append(f"tracking on: {on.group(4)} of {on.group(3)} in-view frames detected (< {MIN_DETECTED_IN_VIEW})")
    if int(on.group(8)) > MAX_FALSE_DETECTIONS:
        failures.append(f"tracking on: {on.group(8)} false detections (> {MAX_FALSE_DETECTIONS})")
    median = float(on.group(11))
    if not median <= MAX_MEDIAN_TRANSLATION_MM:
        failures.append(f"tracking on: median translation {median} mm (> {MAX_MEDIAN_TRANSLATION_MM})")
    return report(failures, "demo check")


if __name__ == "__main__":
    sys.exit(main())
