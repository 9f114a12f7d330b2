"""Fail early, with the fix in the message, when a Debian Python package is missing."""
import importlib

DEBIAN_PACKAGES = {"torch": "python3-torch", "onnx": "python3-onnx", "numpy": "python3-numpy", "cv2": "python3-opencv"}


def require_modules(*names):
    """Import each module or raise ImportError saying which Debian package to install."""
    for name in names:
        try:
            importlib.import_module(name)
        except ImportError as error:
            package = DEBIAN_PACKAGES.get(name, name)
            raise ImportError(
                f"this interpreter cannot import '{name}': install Debian's {package} "
                f"(the setup script installs python3-torch and python3-onnx, which bring "
                f"python3-numpy) and run the tools and tests with /usr/bin/python3.") from error
