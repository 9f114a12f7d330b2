"""Loading trained HMD-EgoPose weights into HmdEgoPose with strict key matching.

Accepted layouts: a raw state_dict; one whose keys carry the training-wrapper prefix
`model.` (real_colibri runs) or `model.module.` (DataParallel, syn_colibri runs) or
`module.`; and any of those wrapped in a dict under 'state_dict' or 'model'.
"""
from collections.abc import Mapping

import torch

# Longest first, so `model.module.` wins over `model.`.
KNOWN_PREFIXES = ("model.module.", "module.model.", "model.", "module.")
WRAPPER_KEYS = ("state_dict", "model")
EXAMPLES_SHOWN = 5


class CheckpointError(RuntimeError):
    """A checkpoint could not be read or does not fit the network."""


def _read(path):
    try:
        return torch.load(str(path), map_location="cpu")
    except FileNotFoundError:
        raise CheckpointError(f"checkpoint file not found: {path}") from None
    except Exception as error:  # torch.load raises many types on garbage input
        raise CheckpointError(
            f"cannot read checkpoint {path}: {type(error).__name__}: {error}. "
            "Expected a file written by torch.save(model.state_dict()).") from error


def _unwrap(loaded, path):
    """Find the tensor mapping inside what torch.load returned."""
    if isinstance(loaded, torch.nn.Module):
        return loaded.state_dict()
    if not isinstance(loaded, Mapping):
        raise CheckpointError(
            f"checkpoint {path} holds a {type(loaded).__name__}, not a state_dict (a dict of tensors).")
    for key in WRAPPER_KEYS:
        inner = loaded.get(key)
        if isinstance(inner, torch.nn.Module):
            return inner.state_dict()
        if isinstance(inner, Mapping):
            return inner
    return loaded


def strip_known_prefix(state_dict):
    """Drop a wrapper prefix carried by most keys; keys without it are kept as they are
    so that they show up as unexpected instead of hiding the real problem."""
    keys = list(state_dict)
    for prefix in KNOWN_PREFIXES:
        if keys and sum(k.startswith(prefix) for k in keys) * 2 > len(keys):
            return {(k[len(prefix):] if k.startswith(prefix) else k): v for k, v in state_dict.items()}
    return dict(state_dict)


def _examples(keys):
    keys = sorted(keys)
    shown = ", ".join(repr(k) for k in keys[:EXAMPLES_SHOWN])
    more = f", ... ({len(keys) - EXAMPLES_SHOWN} more)" if len(keys) > EXAMPLES_SHOWN else ""
    return shown + more


def _mismatch_message(path, missing, unexpected, wrong_shapes):
    lines = [f"checkpoint {path} does not match the HMD-EgoPose network (iter=0, 1 class):"]
    if missing:
        lines.append(f"  {len(missing)} missing key(s): {_examples(missing)}")
    if unexpected:
        lines.append(f"  {len(unexpected)} unexpected key(s): {_examples(unexpected)}")
    if wrong_shapes:
        shown = "; ".join(f"{k}: checkpoint {tuple(a)} vs model {tuple(b)}"
                          for k, a, b in wrong_shapes[:EXAMPLES_SHOWN])
        lines.append(f"  {len(wrong_shapes)} shape mismatch(es): {shown}")
    if any("iterative_submodel" in k for k in unexpected):
        lines.append("  The checkpoint was trained with --iter>=1 (iterative refinement); "
                     "only iter=0 models are supported.")
    lines.append("  Expected the keys of HmdEgoPose().state_dict() (e.g. "
                 "'backbone_net.model._conv_stem.conv.weight'), optionally prefixed by 'model.' or "
                 "'model.module.'. Pass a checkpoint saved by the HMD-EgoPose training script "
                 "(train_weights/*.pth), or export without --checkpoint for seeded weights.")
    return "\n".join(lines)


def load_checkpoint(model, path):
    """Load `path` into `model` with strict=True; raise CheckpointError on any mismatch."""
    state_dict = strip_known_prefix(_unwrap(_read(path), path))
    expected = model.state_dict()
    missing = [k for k in expected if k not in state_dict]
    unexpected = [k for k in state_dict if k not in expected]
    wrong_shapes = [(k, tuple(getattr(v, "shape", ())), tuple(expected[k].shape))
                    for k, v in state_dict.items()
                    if k in expected and tuple(getattr(v, "shape", ())) != tuple(expected[k].shape)]
    if missing or unexpected or wrong_shapes:
        raise CheckpointError(_mismatch_message(path, missing, unexpected, wrong_shapes))
    model.load_state_dict(state_dict, strict=True)
    return model
