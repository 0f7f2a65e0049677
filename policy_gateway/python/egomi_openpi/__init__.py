"""egomi_openpi: EgoMI's pose conventions for openpi training, in numpy only.

- rot6d: 6-D rotation encode / Gram-Schmidt decode, layouts "columns" (default) and "rows".
- ee_vector: pack / unpack of the 29-D vector [r6 L, p3 L, g L, r6 R, p3 R, g R, r6 H, p3 H].
- relative: model input relative to the right hand; action chunks relative to "now".
- transforms: EgoMIRelativeInputs / EgoMIAbsoluteActions, openpi DataTransformFn's.
- policy_io: EgoMIInputs / EgoMIOutputs, EgoMI names <-> π0's model inputs and outputs.
- dataset_meta: the rot6d layout a dataset's meta/info.json declares, and its check.

Each mirrors the C++ of services/math (tested against it to 1e-9 by
tests/integration/openpi_module). Usage: docs/openpi_training.md.
"""

from .dataset_meta import check_dataset_layout, rot6d_layout_from_info
from .errors import EgoMIMathError
from .ee_vector import EE_DIM, field_name, pack_ee, unpack_ee
from .policy_io import EgoMIInputs, EgoMIOutputs
from .relative import (actions_to_absolute, actions_to_relative, from_relative_state,
                       to_relative_state)
from .rot6d import DEFAULT_LAYOUT, LAYOUTS, check_layout, decode_rot6d, encode_rot6d
from .transforms import EgoMIAbsoluteActions, EgoMIRelativeInputs

__all__ = [
    "DEFAULT_LAYOUT", "EE_DIM", "LAYOUTS", "EgoMIAbsoluteActions", "EgoMIInputs",
    "EgoMIMathError", "EgoMIOutputs", "EgoMIRelativeInputs", "actions_to_absolute",
    "actions_to_relative", "check_dataset_layout", "check_layout", "decode_rot6d",
    "encode_rot6d", "field_name", "from_relative_state", "pack_ee", "rot6d_layout_from_info",
    "to_relative_state", "unpack_ee",
]
