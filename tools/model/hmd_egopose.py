"""HMD-EgoPose at iter=0: EfficientNet-B0 + 3-cell BiFPN + five heads (docs/network.md)."""
from torch import nn

from .bifpn import BiFPNCell
from .efficientnet import BackboneNet
from .heads import BoxHead, ClassHead, HandHead, RotationHead, TranslationHead

FPN_CHANNELS = 64
FPN_CELLS = 3
BACKBONE_TAP_CHANNELS = (40, 112, 320)  # C3, C4, C5
OUTPUT_NAMES = ("feat1", "feat2", "feat3", "feat4", "feat5",
                "regression", "classification", "rotation", "translation_raw", "hand")
SIZE_MULTIPLE = 128  # P7 stride: BiFPN up/down-sampled sizes only match for multiples


class HmdEgoPose(nn.Module):
    """forward(x) -> (features[5], regression, classification, rotation, translation_raw, hand).

    Submodules are registered in the original order, so the state_dict order matches too.
    """

    def __init__(self):
        super().__init__()
        self.bifpn = nn.Sequential(*[
            BiFPNCell(FPN_CHANNELS, BACKBONE_TAP_CHANNELS if i == 0 else None)
            for i in range(FPN_CELLS)])
        self.regressor = BoxHead(FPN_CHANNELS)
        self.classifier = ClassHead(FPN_CHANNELS)
        self.backbone_net = BackboneNet()
        self.rotation_net = RotationHead(FPN_CHANNELS)
        self.translation_net = TranslationHead(FPN_CHANNELS)
        self.hand_net = HandHead(FPN_CHANNELS)

    def forward(self, x):
        features = self.bifpn(self.backbone_net(x))
        return (features,
                self.regressor(features),
                self.classifier(features),
                self.rotation_net(features),
                self.translation_net(features),
                self.hand_net(features))


def count_trainable_parameters(model):
    return sum(p.numel() for p in model.parameters() if p.requires_grad)
