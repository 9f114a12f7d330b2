"""Python-side tooling for the egopose runtime (model definition, ONNX export, anchors)."""
