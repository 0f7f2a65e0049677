"""The rot6d layout a LeRobot dataset written by the EgoMI converter declares.

The converter writes it into meta/info.json as ``{"egomi": {"rot6d_layout": "columns"}}``
(a flat key ``"egomi.rot6d_layout"`` is accepted too). Training must use it, and the
gateway's ``rot6d_layout`` must equal it: decoding with the other layout silently
transposes every rotation.
"""

from .errors import EgoMIMathError
from .rot6d import check_layout


def rot6d_layout_from_info(info):
    """The layout named in a parsed meta/info.json; EgoMIMathError when absent or invalid."""
    nested = info.get("egomi")
    layout = nested.get("rot6d_layout") if isinstance(nested, dict) else None
    if layout is None:
        layout = info.get("egomi.rot6d_layout")
    if layout is None:
        raise EgoMIMathError("meta/info.json: no egomi.rot6d_layout (not written by the "
                             "EgoMI converter?)")
    try:
        return check_layout(layout)
    except EgoMIMathError as e:
        raise EgoMIMathError(f"meta/info.json: egomi.{e}") from None


def check_dataset_layout(info, layout):
    """Raises EgoMIMathError unless the dataset's layout equals ``layout`` (the config's)."""
    found = rot6d_layout_from_info(info)
    if found != check_layout(layout):
        raise EgoMIMathError(f"meta/info.json: egomi.rot6d_layout is '{found}' but the config "
                             f"says '{layout}'; a mismatch transposes every rotation")
