"""Export F.pad with static amounts as one plain ONNX Pad node at opset >= 11.

From opset 11 on, Pad takes its amounts as an input tensor, and torch 1.13 builds that
tensor in-graph (ConstantOfShape, Concat, Reshape, a step -1 Slice, Transpose, Cast).
Its constant folder cannot fold the step -1 Slice, so every one of the 328 Pads would
drag a small int64 subgraph along (about 6,700 nodes instead of about 1,500). Our pads
are Python ints fixed at trace time, so this symbolic writes them as one int64 constant.
"""
import contextlib

import torch
from torch.onnx import symbolic_helper, symbolic_opset11

FIRST_TENSOR_PADS_OPSET = 11


def _static_pad(g, input, pad, mode, value):
    try:
        mode_name = symbolic_helper._parse_arg(mode, "s")
        amounts = symbolic_helper._parse_arg(pad, "is")  # torch order: last axis first
        fill = 0.0 if symbolic_helper._is_none(value) else float(symbolic_helper._parse_arg(value, "f"))
    except Exception:  # amounts or fill not static: let torch handle it
        return symbolic_opset11.pad(g, input, pad, mode, value)
    rank = symbolic_helper._get_tensor_rank(input)
    if mode_name != "constant" or rank is None or input.type().scalarType() != "Float":
        return symbolic_opset11.pad(g, input, pad, mode, value)
    begins, ends = [0] * rank, [0] * rank
    for i in range(len(amounts) // 2):
        axis = rank - 1 - i
        begins[axis], ends[axis] = amounts[2 * i], amounts[2 * i + 1]
    pads = g.op("Constant", value_t=torch.tensor(begins + ends, dtype=torch.int64))
    if fill == 0.0:  # ONNX's default fill: leave the optional input out
        return g.op("Pad", input, pads, mode_s="constant")
    fill_value = g.op("Constant", value_t=torch.tensor(fill, dtype=torch.float32))
    return g.op("Pad", input, pads, fill_value, mode_s="constant")


@contextlib.contextmanager
def static_pad_symbolic(opset):
    """Within the block, exports at `opset` write static pads as constants."""
    if opset < FIRST_TENSOR_PADS_OPSET:  # opset 9/10 Pad already takes a pads attribute
        yield
        return
    torch.onnx.register_custom_op_symbolic("aten::pad", _static_pad, opset)
    try:
        yield
    finally:
        torch.onnx.unregister_custom_op_symbolic("aten::pad", opset)
