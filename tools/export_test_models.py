#!/usr/bin/env python3
"""Export every model variant the test suite and the demo use, once per checkout.

Variants are exported in parallel worker processes into --out-dir (default build/models). A
variant is skipped when its files exist and were made by the same model and export code (a
stamp holds a hash of the model and export code, EXPORT_SOURCES).

  /usr/bin/python3 tools/export_test_models.py [--out-dir build/models] [--only NAME ...] [--jobs N]
"""
import argparse
import ast
import concurrent.futures
import hashlib
import multiprocessing
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

# (opset, size, keep_bn): every opset at 256 with BN folded, BN kept at two opsets, and 384.
VARIANTS = [(op, 256, False) for op in range(9, 18)] + [(11, 256, True), (17, 256, True), (9, 384, False),
                                                        (13, 384, False)]
SUFFIXES = (".onnx", ".input.npy", ".reference.npz")


# The code that shapes an export's bytes; a change to any of it (not to its comments or
# docstrings) re-exports every variant.
EXPORT_SOURCES = ["tools/export_onnx.py", "tools/onnx_static_pad.py", "tools/__init__.py"]


def code_without_docs(path):
    """The file's syntax tree without docstrings (comments are not in it): what shapes an export."""
    tree = ast.parse(path.read_text(), str(path))
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) and \
                isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str):
            node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree)


def code_hash():
    h = hashlib.sha256()
    sources = sorted((ROOT / "tools" / "model").glob("*.py")) + [ROOT / p for p in EXPORT_SOURCES]
    for path in sources:
        h.update(path.name.encode())
        h.update(code_without_docs(path).encode())
    return h.hexdigest()[:16]


def export_variant(task):
    """Exports one variant (in a worker process); returns a line for the log."""
    import warnings

    import numpy as np
    import torch
    from tools import export_onnx as ex
    opset, size, keep_bn, out_dir, stamp_value = task
    warnings.simplefilter("ignore")  # torch's constant-folding notes on the opset >= 11 pad subgraphs
    base = ex.default_name(opset, size, keep_bn)
    out = Path(out_dir)
    t0 = time.perf_counter()
    torch.manual_seed(0)
    torch.set_num_threads(1)
    model = ex.build_model(None, 0, size)
    sample = ex.seeded_sample_input(size, 0)
    np.save(out / f"{base}.input.npy", sample.numpy())
    np.savez(out / f"{base}.reference.npz", **ex.reference_outputs(model, sample))
    ex.export(model, sample, out / f"{base}.onnx", opset, keep_bn)
    (out / f"{base}.stamp").write_text(stamp_value)
    return f"exported {base} in {time.perf_counter() - t0:.1f} s"


def run_tasks(function, tasks, jobs):
    """Runs function(task) for every task, printing the line each returns. One process per core:
    the exporter is mostly single-threaded, so exports overlap well."""
    jobs = max(1, min(jobs, len(tasks)))
    if jobs == 1:
        for task in tasks:
            print(function(task), flush=True)
        return
    with concurrent.futures.ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        for line in pool.map(function, tasks):
            print(line, flush=True)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out-dir", type=Path, default=ROOT / "build" / "models")
    parser.add_argument("--only", nargs="*", help="export only these base names")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="parallel exports (default: cores)")
    args = parser.parse_args(argv)
    try:
        from tools import export_onnx as ex
    except ImportError as error:
        print(f"export_test_models: {error}; run tools/setup.sh (python3-torch, python3-onnx) and use "
              f"/usr/bin/python3", file=sys.stderr)
        return 1

    args.out_dir.mkdir(parents=True, exist_ok=True)
    stamp_value = code_hash()
    started = time.perf_counter()
    todo = []
    for opset, size, keep_bn in VARIANTS:
        base = ex.default_name(opset, size, keep_bn)
        if args.only and base not in args.only:
            continue
        files = [args.out_dir / f"{base}{suffix}" for suffix in SUFFIXES]
        stamp = args.out_dir / f"{base}.stamp"
        if not (all(f.exists() for f in files) and stamp.exists() and stamp.read_text() == stamp_value):
            todo.append((opset, size, keep_bn, str(args.out_dir), stamp_value))
    run_tasks(export_variant, todo, args.jobs)
    print(f"export_test_models: {len(todo)} exported, {time.perf_counter() - started:.1f} s, in {args.out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
