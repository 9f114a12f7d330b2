"""PyTorch definition of HMD-EgoPose (iter=0, 1 class), described in docs/network.md."""
from ..dependencies import require_modules

require_modules("torch")  # before any torch import: says what to install if it is missing

from .checkpoint import CheckpointError, load_checkpoint
from .hmd_egopose import OUTPUT_NAMES, SIZE_MULTIPLE, HmdEgoPose, count_trainable_parameters

__all__ = ["CheckpointError", "HmdEgoPose", "OUTPUT_NAMES", "SIZE_MULTIPLE",
           "count_trainable_parameters", "load_checkpoint"]
