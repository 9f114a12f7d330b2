"""The one BatchNorm flavour used everywhere in the network (eps 1e-3, TF momentum 0.99)."""
from torch import nn

BN_EPS = 1e-3
BN_MOMENTUM = 0.01  # irrelevant at inference; kept to mirror the original


def batch_norm(channels):
    return nn.BatchNorm2d(channels, eps=BN_EPS, momentum=BN_MOMENTUM)
