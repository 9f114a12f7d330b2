#!/usr/bin/env python3
"""How much of an fp16 run's error the network itself imposes, measured in PyTorch alone.

Two floors per output, as max|err| / max|fp32| against the untouched fp32 model:
  weights      every convolution's weights and bias rounded to fp16, all arithmetic in fp32
               (what `egopose convert --precision fp16` stores; batch norm kept in fp32, which is
               gentler than the converter's rounding of the folded weights);
  activations  the weights as above and every module's output rounded to fp16 (fp16 storage
               between ops), arithmetic still in fp32: what an fp16 runtime whose every op
               accumulated in fp32 would come close to.
An fp16 runtime cannot beat the first floor; its excess over the second is its arithmetic's.

  /usr/bin/python3 tools/fp16_rounding_floor.py                       # the seeded stand-in at 256
  /usr/bin/python3 tools/fp16_rounding_floor.py --checkpoint last.pth --size 128 \
      --frames DIR --count 6                                            # a trained model on rendered frames
"""
import argparse
import sys
from pathlib import Path

import numpy as np
import torch

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from tools import export_onnx as ex  # noqa: E402


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--checkpoint", help="trained weights (default: the seeded stand-in of the test exports)")
    p.add_argument("--size", type=int, default=256)
    p.add_argument("--frames", help="a make_dataset.py folder: score its first --count frames "
                                    "(default: the exports' seeded sample input)")
    p.add_argument("--count", type=int, default=4)
    return p.parse_args(argv)


def inputs(args):
    if not args.frames:
        return [ex.seeded_sample_input(args.size, 0)]
    import cv2
    from tools.syndrill import targets
    out = []
    for i in range(args.count):
        path = Path(args.frames) / f"{i:04d}.png"
        image = cv2.imread(str(path))
        if image is None:
            sys.exit(f"fp16_rounding_floor: cannot read {path}")
        out.append(torch.from_numpy(targets.network_input(cv2.cvtColor(image, cv2.COLOR_BGR2RGB), args.size))[None])
    return out


def relative_errors(got, ref):
    return {k: float(np.abs(got[k] - ref[k]).max() / max(np.abs(ref[k]).max(), 1e-30)) for k in ref}


def main(argv=None):
    args = parse_args(argv)
    torch.set_num_threads(1)
    torch.manual_seed(0)
    model = ex.build_model(args.checkpoint, 0, args.size)
    samples = inputs(args)
    refs = [ex.reference_outputs(model, x) for x in samples]
    with torch.no_grad():
        for module in model.modules():
            if isinstance(module, torch.nn.Conv2d):
                module.weight.copy_(module.weight.half().float())
                if module.bias is not None:
                    module.bias.copy_(module.bias.half().float())
    worst = {"weights": {}, "activations": {}}
    leaves = [m for m in model.modules() if not list(m.children())]
    for x, ref in zip(samples, refs):
        for floor in ("weights", "activations"):
            hooks = []
            if floor == "activations":
                hooks = [m.register_forward_hook(lambda _m, _i, out: out.half().float() if torch.is_tensor(out) else out)
                         for m in leaves]
            errors = relative_errors(ex.reference_outputs(model, x), ref)
            for h in hooks:
                h.remove()
            for k, e in errors.items():
                worst[floor][k] = max(worst[floor].get(k, 0.0), e)
    print(f"{len(samples)} input(s), {'checkpoint ' + args.checkpoint if args.checkpoint else 'seeded stand-in'}, "
          f"{args.size}x{args.size}: worst max|err| / max|fp32| per output")
    names = list(refs[0])
    print(f"{'floor':<12}" + "".join(f"{n:>16}" for n in names))
    for floor, errors in worst.items():
        print(f"{floor:<12}" + "".join(f"{errors[n]:>16.2e}" for n in names))


if __name__ == "__main__":
    main()
