"""EgoMI samples <-> π0's model inputs and outputs, as openpi data transforms.

EgoMIInputs plays the part of openpi's AlohaInputs for EgoMI: it takes the keys the EgoMI
gateway sends (and that the RepackTransform gives the dataset the same names)

    {"state": (D,), "images": {"cam_high", "cam_left_wrist", "cam_right_wrist"},
     "prompt": str, "actions": (H, D) in training}

and returns π0's names: ``image`` {base_0_rgb, left_wrist_0_rgb, right_wrist_0_rgb} as HWC
uint8, ``image_mask``, ``state``, ``actions``, ``prompt``. Images may be CHW or HWC, uint8
or float in [0, 1] (LeRobot decodes videos to float CHW). A missing wrist camera becomes a
black image with a False mask; the head camera is required.

EgoMIOutputs keeps the first 29 action dimensions (π0 pads to 32; the gateway accepts
exactly 29). Neither changes a frame: relative frames are transforms.py's job.
"""

import dataclasses

import numpy as np

from .ee_vector import EE_DIM
from .errors import EgoMIMathError

MODEL_IMAGE_NAMES = ("base_0_rgb", "left_wrist_0_rgb", "right_wrist_0_rgb")


def to_hwc_uint8(image):
    """(3, H, W) or (H, W, 3), uint8 or float in [0, 1] -> (H, W, 3) uint8."""
    image = np.asarray(image)
    if image.ndim != 3 or 3 not in (image.shape[0], image.shape[-1]):
        raise EgoMIMathError(f"image: expected (3, H, W) or (H, W, 3), found {image.shape}")
    if np.issubdtype(image.dtype, np.floating):
        image = (255.0 * np.clip(image, 0.0, 1.0) + 0.5).astype(np.uint8)
    if image.shape[0] == 3 and image.shape[-1] != 3:
        image = np.transpose(image, (1, 2, 0))
    return np.ascontiguousarray(image, dtype=np.uint8)


@dataclasses.dataclass(frozen=True)
class EgoMIInputs:
    """Gateway / repacked dataset sample -> π0 model input (see the module comment)."""

    camera_keys: tuple = ("cam_high", "cam_left_wrist", "cam_right_wrist")
    images_key: str = "images"

    def __call__(self, data: dict) -> dict:
        if self.images_key not in data or "state" not in data:
            raise EgoMIMathError(f"EgoMIInputs: need '{self.images_key}' and 'state', "
                                 f"found keys {sorted(data)}")
        images = data[self.images_key]
        head_key = self.camera_keys[0]
        if head_key not in images:
            raise EgoMIMathError(f"EgoMIInputs: head camera '{head_key}' missing "
                                 f"(images: {sorted(images)})")
        head = to_hwc_uint8(images[head_key])
        out_images, masks = {}, {}
        for name, key in zip(MODEL_IMAGE_NAMES, self.camera_keys):
            present = key in images
            out_images[name] = to_hwc_uint8(images[key]) if present else np.zeros_like(head)
            masks[name] = np.bool_(present)
        out = {"image": out_images, "image_mask": masks, "state": np.asarray(data["state"])}
        if "actions" in data:
            out["actions"] = np.asarray(data["actions"])
        if "prompt" in data:
            prompt = data["prompt"]
            out["prompt"] = prompt.decode("utf-8") if isinstance(prompt, bytes) else prompt
        return out


@dataclasses.dataclass(frozen=True)
class EgoMIOutputs:
    """Model output -> {"actions": (H, 29)}: drops π0's padding (and the echoed state)."""

    action_dim: int = EE_DIM

    def __call__(self, data: dict) -> dict:
        return {"actions": np.asarray(data["actions"])[..., :self.action_dim]}
