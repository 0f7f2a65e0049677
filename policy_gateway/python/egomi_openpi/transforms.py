"""openpi data transforms applying EgoMI's relative frames (docs/openpi_training.md).

Each class is a frozen dataclass with ``__call__(self, data: dict) -> dict``, which is all
openpi's ``DataTransformFn`` protocol (src/openpi/transforms.py) asks; openpi itself is not
imported, so the classes drop into a ``DataConfig`` and are testable without it. They
return a new dict (a shallow copy); values they do not name are passed through.

Where they go in a DataConfig (openpi applies ``repack_transforms`` only to dataset samples,
never in a served policy; ``data_transforms`` both in training and when serving):

- With the EgoMI gateway (it sends the relative state and maps relative chunks back
  itself): EgoMIRelativeInputs in ``repack_transforms.inputs``, after the RepackTransform,
  and no EgoMIAbsoluteActions. Should it land in ``data_transforms`` by mistake, the first
  served request (which has no actions) fails with a message saying so, instead of
  converting the already relative state a second time.
- With a client that speaks absolute poses: EgoMIRelativeInputs(require_actions=False) in
  ``data_transforms.inputs`` and EgoMIAbsoluteActions in ``data_transforms.outputs``.
"""

import dataclasses

from .errors import EgoMIMathError
from .relative import (actions_to_absolute, actions_to_relative, from_relative_state,
                       to_relative_state)
from .rot6d import DEFAULT_LAYOUT, check_layout


def _require(data, key, who):
    if key not in data:
        raise EgoMIMathError(f"{who}: no '{key}' in the sample (keys: {sorted(data)})")
    return data[key]


@dataclasses.dataclass(frozen=True)
class EgoMIRelativeInputs:
    """Absolute state + absolute action chunk -> relative state + relative chunk.

    The chunk is made relative with the ABSOLUTE state (each end-effector relative to its
    own pose now), and only then is the state itself made relative (left hand and head
    relative to the right hand). ``layout`` must be the dataset's ``egomi.rot6d_layout``.
    A sample without ``actions_key`` is an error unless ``require_actions`` is False (then
    only its state is converted): see the module comment.
    """

    layout: str = DEFAULT_LAYOUT
    state_key: str = "state"
    actions_key: str = "actions"
    require_actions: bool = True

    def __post_init__(self):
        check_layout(self.layout)

    def __call__(self, data: dict) -> dict:
        state_W = _require(data, self.state_key, "EgoMIRelativeInputs")
        if self.require_actions and self.actions_key not in data:
            raise EgoMIMathError(
                f"EgoMIRelativeInputs: no '{self.actions_key}' in the sample: this is a served "
                "request, and with the EgoMI gateway (which sends the relative state) the "
                "transform belongs in repack_transforms, applied in training only; use "
                "require_actions=False only for a client that sends the absolute state")
        out = dict(data)
        if self.actions_key in data:
            out[self.actions_key] = actions_to_relative(data[self.actions_key], state_W,
                                                        self.layout)
        out[self.state_key] = to_relative_state(state_W, self.layout)
        return out


@dataclasses.dataclass(frozen=True)
class EgoMIAbsoluteActions:
    """Relative action chunk -> absolute world-frame chunk, as an output transform.

    In openpi's output pipeline ``data[state_key]`` is the state the model saw (after
    Unnormalize), i.e. the relative model input when EgoMIRelativeInputs produced it:
    ``state_is_relative=True`` (the default) first recovers the absolute state with
    from_relative_state. A sample without ``actions_key`` is returned unchanged.
    """

    layout: str = DEFAULT_LAYOUT
    state_key: str = "state"
    actions_key: str = "actions"
    state_is_relative: bool = True

    def __post_init__(self):
        check_layout(self.layout)

    def __call__(self, data: dict) -> dict:
        if self.actions_key not in data:
            return data
        state = _require(data, self.state_key, "EgoMIAbsoluteActions")
        state_W = from_relative_state(state, self.layout) if self.state_is_relative else state
        out = dict(data)
        out[self.actions_key] = actions_to_absolute(data[self.actions_key], state_W, self.layout)
        return out
