"""Swish written as plain x * sigmoid(x), so ONNX export yields Sigmoid + Mul."""
import torch
from torch import nn


class Swish(nn.Module):
    def forward(self, x):
        return x * torch.sigmoid(x)
