#!/usr/bin/python3
"""Benchmark egopose against ONNX Runtime and PyTorch on the same ONNX file and input.

  /usr/bin/python3 bench/peers/run_peers.py [--model-dir build/models] [--build build/release]
      [--threads 1,2] [--runs 30] [--warmup 3] [--out build/peers]

For every thread count, all peers run in the same invocation, pinned to the same CPUs, and take
turns run by run (the order rotates every round), so machine noise hits everyone alike. ONNX
Runtime and PyTorch are long-lived workers (ort_bench.js, torch_bench.py); ours is one
`egopose bench --runs CHUNK` per turn, whose own first run is its warm-up. Each peer's outputs
on the model's sample input are checked against the PyTorch .reference.npz. The opset-9 export
shows ONNX Runtime's Pad+MaxPool fusion bug: all optimizations (expected WRONG) vs none.
Writes OUT/peers.json (every timing) and OUT/peers.png (medians).
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))
import png_chart  # noqa: E402

RTOL = 1e-4  # max|err| <= RTOL * max(1, max|ref|), per output


@dataclass
class Row:
    model: str
    peer: str
    threads: int
    times_ms: list = field(default_factory=list)
    min_ms: float = None
    load_ms: float = None
    peak_rss_bytes: int = None
    correct: bool = None
    check: str = "unchecked"
    errors: dict = field(default_factory=dict)
    unavailable: str = None
    extra: dict = field(default_factory=dict)

    @property
    def median_ms(self):
        return statistics.median(self.times_ms) if self.times_ms else None


def tail(text, lines=1):
    text = (text or "").strip().splitlines()
    return " | ".join(text[-lines:]) if text else "no output"


class ServedPeer:
    """A worker speaking the line protocol of ort_bench.js / torch_bench.py."""

    def __init__(self, row, argv, log_path):
        self.row, self.log_path = row, log_path
        self.log = open(log_path, "w")
        self.proc = subprocess.Popen(argv, stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self.log,
                                     text=True, bufsize=1)
        ready = self.request(None)
        if ready and ready.get("ready"):
            row.load_ms = ready.get("load_ms")
            row.extra["version"] = ready.get("version")

    def request(self, command):
        if self.row.unavailable:
            return None
        try:
            if command is not None:
                self.proc.stdin.write(command + "\n")
                self.proc.stdin.flush()
            line = self.proc.stdout.readline()
        except (BrokenPipeError, OSError) as error:
            line = ""
            self.log.write(f"driver: {error}\n")
        if not line:
            self.proc.wait()
            self.log.flush()
            self.row.unavailable = f"worker exited ({self.proc.returncode}): {tail(self.log_path.read_text())}"
            return None
        reply = json.loads(line)
        if "error" in reply:
            self.row.unavailable = f"worker error: {reply['error']}"
            return None
        return reply

    def turn(self, count):
        reply = self.request(f"run {count}")
        if reply:
            self.row.times_ms += reply["times_ms"]

    def save(self, directory):
        return self.request(f"save {directory}") is not None

    def close(self):
        reply = self.request("quit")
        if reply:
            self.row.peak_rss_bytes = reply.get("peak_rss_bytes")
        if self.proc.poll() is None:
            try:
                self.proc.stdin.close()
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self.log.close()


class MissingPeer:
    """A peer that cannot run here; it keeps its row so the table says why."""

    def __init__(self, row):
        self.row = row

    def close(self):
        pass


class OursPeer:
    """egopose through its CLI: `bench --json` per turn, `run` for the outputs."""

    def __init__(self, row, exe, egp, input_path, threads, pin):
        self.row, self.exe, self.egp, self.input, self.threads, self.pin = row, exe, egp, input_path, threads, pin
        self.mins, self.loads, self.rss = [], [], []

    def _call(self, args, timeout=600):
        try:
            done = subprocess.run(self.pin + [str(self.exe)] + args, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return None, f"timed out after {timeout} s"
        if done.returncode != 0:
            return None, f"exit {done.returncode}: {tail(done.stderr or done.stdout)}"
        return done.stdout, None

    def turn(self, count):
        if self.row.unavailable:
            return
        # The peers' input: bench's own default (uniform noise) runs ~5 % slower than this image.
        out, error = self._call(["bench", str(self.egp), "--threads", str(self.threads), "--runs", str(count),
                                 "--input", str(self.input), "--json"])
        if error:
            self.row.unavailable = f"bench {error}"
            return
        try:
            result = json.loads([line for line in out.splitlines() if line.startswith("{")][-1])
        except (IndexError, ValueError):
            self.row.unavailable = f"bench printed no JSON: {tail(out)}"
            return
        # Per-run times if the CLI gives them; otherwise this turn's median (exact when count is 1).
        self.row.times_ms += result.get("times_ms") or [result["median_ms"]]
        self.mins.append(result["min_ms"])
        self.loads.append(result.get("load_ms", 0) + result.get("prepare_ms", 0))
        self.rss.append(result.get("peak_rss_bytes") or 0)
        for key in ("load_ms", "prepare_ms", "first_run_ms", "arena_bytes", "packed_weight_bytes", "ops", "isa"):
            if key in result:
                self.row.extra.setdefault(key + "_per_invocation", []).append(result[key])

    def save(self, directory):
        if self.row.unavailable:
            return False
        _, error = self._call(["run", str(self.egp), "--input", str(self.input), "--output-dir", str(directory),
                               "--threads", str(self.threads)])
        if error:
            self.row.check = f"run {error}"
            return False
        return True

    def close(self):
        if self.mins:
            self.row.min_ms = min(self.mins)
            self.row.load_ms = statistics.median(self.loads)
            self.row.peak_rss_bytes = max(self.rss)


def check_outputs(row, directory, reference):
    """Compares every reference output; fills row.correct, row.check and row.errors."""
    wrong = []
    for name in reference.files:
        ref = reference[name]
        path = Path(directory) / f"{name}.npy"
        if not path.exists():
            wrong.append(f"{name} missing")
            continue
        out = np.load(path)
        if out.shape != ref.shape:
            wrong.append(f"{name} shape {out.shape} != {ref.shape}")
            continue
        err = float(np.max(np.abs(out.astype(np.float64) - ref)))
        tol = RTOL * max(1.0, float(np.max(np.abs(ref))))
        row.errors[name] = {"max_abs_err": err, "tol": tol}
        if not err <= tol:  # also catches NaN
            wrong.append(f"{name} max|err| {err:.4g} > tol {tol:.2g}")
    row.correct = not wrong
    row.check = "yes" if not wrong else "WRONG: " + "; ".join(wrong)


def convert(exe, onnx_path, egp_path):
    if not exe.exists():
        return f"no {exe} (build it: tools/build.sh)"
    try:
        done = subprocess.run([str(exe), "convert", str(onnx_path), "-o", str(egp_path)], capture_output=True,
                              text=True, timeout=600)
    except subprocess.TimeoutExpired:
        return "convert timed out"
    if done.returncode != 0 or not egp_path.exists():
        return f"convert failed ({done.returncode}): {tail(done.stderr or done.stdout)}"
    return None


def ensure_models(model_dir, bases):
    missing = [b for b in bases if not all((model_dir / f"{b}{s}").exists()
                                           for s in (".onnx", ".input.npy", ".reference.npz"))]
    if missing:
        print(f"exporting {' '.join(missing)} into {model_dir}", flush=True)
        subprocess.run([sys.executable, str(ROOT / "tools" / "export_test_models.py"), "--out-dir", str(model_dir),
                        "--only", *missing], check=True)


def pin_prefix(threads, enabled):
    cpus = sorted(os.sched_getaffinity(0))
    if not enabled or not shutil.which("taskset") or threads > len(cpus):
        return []
    return ["taskset", "-c", ",".join(str(c) for c in cpus[:threads])]


def benchmark_threads(args, threads, models, ours_egp, log_dir):
    """Starts every peer for one thread count, interleaves their runs, checks their outputs."""
    pin = pin_prefix(threads, not args.no_pin)
    node = shutil.which("node")
    ort_ok = node and (HERE / "node_modules" / "onnxruntime-node" / "package.json").exists()
    # Workers start one after another, so their warm-ups do not overlap, and then take turns.
    peers = []
    for base, ort_levels, with_torch in models:
        onnx_path, input_path = args.model_dir / f"{base}.onnx", args.model_dir / f"{base}.input.npy"
        if "ours" in args.peers:
            row = Row(base, "ours", threads)
            row.unavailable = ours_egp[base][1]
            peers.append(OursPeer(row, args.build / "egopose", ours_egp[base][0], input_path, threads, pin))
        if "ort" in args.peers:
            for level in ort_levels:
                row = Row(base, f"onnxruntime opt={level}", threads)
                if not ort_ok:
                    row.unavailable = ("no node on PATH" if not node else
                                       "onnxruntime-node not installed (tools/setup.sh --peers)")
                    peers.append(MissingPeer(row))
                    continue
                argv = pin + [node, str(HERE / "ort_bench.js"), str(onnx_path), "--input", str(input_path),
                              "--threads", str(threads), "--opt", level, "--warmup", str(args.warmup), "--serve"]
                peers.append(ServedPeer(row, argv, log_dir / f"ort_{base}_{level}_t{threads}.log"))
        if "torch" in args.peers and with_torch:
            row = Row(base, "pytorch", threads)
            argv = pin + [sys.executable, str(HERE / "torch_bench.py"), "--input", str(input_path),
                          "--threads", str(threads), "--warmup", str(args.warmup), "--serve"]
            peers.append(ServedPeer(row, argv, log_dir / f"torch_t{threads}.log"))
    print(f"  {threads} thread(s), pinned with {' '.join(pin) or 'nothing'}: "
          f"{sum(not p.row.unavailable for p in peers)} peers ready", flush=True)
    rounds = math.ceil(args.runs / args.chunk)
    for r in range(rounds):
        count = min(args.chunk, args.runs - r * args.chunk)
        order = peers[r % len(peers):] + peers[:r % len(peers)]
        for peer in order:
            if not peer.row.unavailable:
                peer.turn(count)
                time.sleep(args.settle)  # lets a previous peer's spinning worker threads go idle
        if sys.stdout.isatty():
            print(f"\r  {threads} thread(s): round {r + 1}/{rounds}", end="", flush=True)
    print(f"\r  {threads} thread(s): {rounds} rounds done", flush=True)
    rows = []
    for peer in peers:
        row = peer.row
        if not row.unavailable:
            out_dir = args.out / "outputs" / f"{row.model}_{row.peer.replace(' ', '_').replace('=', '_')}_t{threads}"
            shutil.rmtree(out_dir, ignore_errors=True)
            out_dir.mkdir(parents=True)
            if peer.save(out_dir):
                with np.load(args.model_dir / f"{row.model}.reference.npz") as reference:
                    check_outputs(row, out_dir, reference)
        peer.close()
        if row.times_ms and row.min_ms is None:
            row.min_ms = min(row.times_ms)
        rows.append(row)
    return rows


def fmt(value, width, precision):
    return f"{'-':>{width}}" if value is None else f"{value:{width}.{precision}f}"


def print_table(rows, args):
    ours = {(r.model, r.threads): r.median_ms for r in rows if r.peer == "ours" and r.median_ms}
    header = (f"{'model':<18} {'peer':<26} {'threads':>7} {'median ms':>10} {'min ms':>9} {'ours/peer':>10} "
              f"{'start ms':>9} {'RSS MB':>7}  correct?")
    versions = {r.peer.split()[0]: r.extra["version"] for r in rows if r.extra.get("version")}
    if versions:
        print("versions: " + ", ".join(f"{k} {v}" for k, v in sorted(versions.items())))
    print(header)
    print("-" * len(header))
    wrong = []
    for r in rows:
        if r.unavailable and not r.times_ms:
            print(f"{r.model:<18} {r.peer:<26} {r.threads:>7}  unavailable: {r.unavailable}")
            continue
        mine = ours.get((r.model, r.threads))
        ratio = mine / r.median_ms if mine and r.median_ms else None
        start = None if r.peer == "pytorch" else r.load_ms  # torch's is seeded-weight calibration, not loading
        rss = r.peak_rss_bytes / 1e6 if r.peak_rss_bytes else None
        check = r.check if not r.unavailable else f"unavailable: {r.unavailable}"
        if r.correct is False:  # the worst output here, all of them below the table
            worst = max(r.errors.items(), key=lambda kv: kv[1]["max_abs_err"] / kv[1]["tol"], default=None)
            bad = sum(1 for e in r.errors.values() if not e["max_abs_err"] <= e["tol"])
            if worst:
                check = (f"WRONG: {bad}/{len(r.errors)} outputs, worst {worst[0]} max|err| "
                         f"{worst[1]['max_abs_err']:.4g} (tol {worst[1]['tol']:.2g})")
            wrong.append(r)
        print(f"{r.model:<18} {r.peer:<26} {r.threads:>7} {fmt(r.median_ms, 10, 2)} {fmt(r.min_ms, 9, 2)} "
              f"{fmt(ratio, 10, 3)} {fmt(start, 9, 0)} {fmt(rss, 7, 0)}  {check}")
    print(f"\n{args.runs} timed runs per peer and thread count after {args.warmup} warm-ups, interleaved "
          f"{args.chunk} run(s) per turn; ours/peer < 1 means ours is faster. start ms: ours = load + prepare, "
          f"ONNX Runtime = session creation. RSS: peak of the peer's process.")
    for r in wrong:
        print(f"{r.peer} on {r.model}, {r.threads} thread(s) is WRONG:")
        for item in r.check.removeprefix("WRONG: ").split("; "):
            print(f"    {item}")


def write_chart(rows, args, path):
    keys = []
    for r in rows:
        if (r.model, r.peer) not in keys:
            keys.append((r.model, r.peer))
    groups = [f"{t} thread{'s' if t > 1 else ''}" for t in args.threads]
    series = []
    for model, peer in keys:
        vals, flags = [], []
        for t in args.threads:
            r = next((x for x in rows if (x.model, x.peer, x.threads) == (model, peer, t)), None)
            vals.append(r.median_ms if r else None)
            flags.append("WRONG" if r and r.correct is False else "")
        if any(vals):
            series.append((f"{peer} {model.replace('egopose_', '')}", vals, flags))
    png_chart.bar_chart(path, f"HMD-EgoPose median latency, {args.runs} runs", groups, series)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--model-dir", type=Path, default=ROOT / "build" / "models")
    parser.add_argument("--build", type=Path, default=ROOT / "build" / "release", help="dir holding egopose")
    parser.add_argument("--model", default="egopose_op13_256", help="main model base name")
    parser.add_argument("--op9-model", default="egopose_op9_256",
                        help="opset-9 export for the ORT fusion check ('none' to skip)")
    parser.add_argument("--threads", default="1,2", help="comma-separated thread counts")
    parser.add_argument("--runs", type=int, default=30, help="timed runs per peer and thread count")
    parser.add_argument("--warmup", type=int, default=3, help="untimed runs per worker before timing")
    parser.add_argument("--chunk", type=int, default=1, help="runs per peer per turn")
    parser.add_argument("--settle", type=float, default=0.02, help="seconds of idle between turns")
    parser.add_argument("--peers", default="ours,ort,torch", help="subset of ours,ort,torch")
    parser.add_argument("--no-pin", action="store_true", help="do not pin with taskset")
    parser.add_argument("--out", type=Path, default=ROOT / "build" / "peers")
    args = parser.parse_args(argv)
    args.model_dir, args.build, args.out = args.model_dir.resolve(), args.build.resolve(), args.out.resolve()
    args.threads = [int(t) for t in args.threads.split(",")]
    args.peers = set(args.peers.split(","))
    if args.runs < 1 or args.chunk < 1 or min(args.threads) < 1 or not args.peers <= {"ours", "ort", "torch"}:
        parser.error("need --runs, --chunk, --threads >= 1 and --peers from ours,ort,torch")

    # (base, ONNX Runtime optimization levels, with PyTorch): PyTorch does not read the ONNX file,
    # so it runs once, on the main model's input (the opset-9 export has the same weights and input).
    models = [(args.model, ["all"], True)]
    if args.op9_model != "none":
        models.append((args.op9_model, ["all", "disabled"], False))
    try:
        ensure_models(args.model_dir, [m[0] for m in models])
    except subprocess.CalledProcessError:
        print("run_peers: exporting the models failed (run with /usr/bin/python3 after tools/setup.sh)",
              file=sys.stderr)
        return 1
    args.out.mkdir(parents=True, exist_ok=True)
    log_dir = args.out / "logs"
    log_dir.mkdir(exist_ok=True)

    ours_egp = {}
    for base, _, _ in models:
        egp = args.out / f"{base}.egp"
        reason = convert(args.build / "egopose", args.model_dir / f"{base}.onnx", egp) if "ours" in args.peers else None
        ours_egp[base] = (egp, reason)
        print(f"ours on {base}: {'unavailable: ' + reason if reason else 'converted to ' + str(egp)}", flush=True)

    load_before = os.getloadavg()[0]
    rows = []
    for threads in args.threads:
        rows += benchmark_threads(args, threads, models, ours_egp, log_dir)
    rows.sort(key=lambda r: ([m[0] for m in models].index(r.model), r.threads))
    load_after = os.getloadavg()[0]
    print()
    print_table(rows, args)
    # Other work on the machine inflates everyone's times; say how busy it was.
    print(f"machine load (1-min average) {load_before:.1f} before, {load_after:.1f} after, "
          f"on {os.cpu_count()} CPUs")

    chart = args.out / "peers.png"
    write_chart(rows, args, chart)
    report = {
        "config": {"runs": args.runs, "warmup": args.warmup, "chunk": args.chunk, "threads": args.threads,
                   "pinned": bool(pin_prefix(1, not args.no_pin)), "rtol": RTOL,
                   "load_average_before": load_before, "load_average_after": load_after,
                   "cpu": next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo")
                                if line.startswith("model name")), None)},
        "rows": [dict(vars(r), median_ms=r.median_ms) for r in rows],
    }
    (args.out / "peers.json").write_text(json.dumps(report, indent=1) + "\n")
    print(f"wrote {args.out / 'peers.json'} and {chart}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
