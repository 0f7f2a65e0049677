"""Relative frames of the EgoMI policy interface on packed 29-D vectors, vectorised with numpy.

Mirrors the packed overloads of services/math/relative.hpp (DESIGN.md, Conventions):

- Model input (to_relative_state / from_relative_state): the right hand stays in the world
  W (X_WR); the left hand becomes X_RL = X_WR^-1 X_WL and the head X_RH = X_WR^-1 X_WH,
  stored where X_WL and X_WH were. Grips unchanged.
- Action chunks (actions_to_relative / actions_to_absolute): step k of each end-effector E
  in {L, R, H} relative to E's own pose at observation time ("now", the ABSOLUTE state):
  X_E_now^-1 X_E_k, as in UMI. Grips stay absolute.

Shapes: a state is (..., D) and a chunk (..., H, D) with the same leading shape, D >= 29.
Entries beyond index 28 (openpi pads to 32) are returned untouched. Inputs are unpacked
(every rot6d re-orthonormalized, validated: EgoMIMathError on NaN or a degenerate rot6d,
naming the index, with the C++ messages) and the result packed in the same layout. The
computation is float64; the result has the input's floating dtype (float64 for integers).
The layout is a required argument on purpose: a wrong one transposes every rotation
without any error.
"""

import numpy as np

from .errors import EgoMIMathError
from .ee_vector import EE_DIM, check_width, pack_ee, unpack_ee
from .rot6d import check_layout


def _as_float64(x, name):
    """(float64 copy of x, the dtype to return)."""
    arr = np.asarray(x)
    if not (np.issubdtype(arr.dtype, np.floating) or np.issubdtype(arr.dtype, np.integer)):
        raise EgoMIMathError(f"{name}: expected a numeric array, found dtype {arr.dtype}")
    out_dtype = arr.dtype if np.issubdtype(arr.dtype, np.floating) else np.dtype(np.float64)
    arr = arr.astype(np.float64)
    check_width(arr, name)
    return arr, out_dtype


def _with_ee(x, ee, out_dtype):
    """x with its first 29 entries replaced by ee, the rest untouched, as out_dtype."""
    out = x.copy()
    out[..., :EE_DIM] = ee
    return out.astype(out_dtype)


def _inv_times(R_a, p_a, R_b, p_b):
    """X_a^-1 X_b for poses (R (..., 3, 3), p (..., 3))."""
    R_aT = np.swapaxes(R_a, -1, -2)
    return R_aT @ R_b, np.einsum("...ij,...j->...i", R_aT, p_b - p_a)


def _times(R_a, p_a, R_b, p_b):
    """X_a X_b for poses (R (..., 3, 3), p (..., 3))."""
    return R_a @ R_b, np.einsum("...ij,...j->...i", R_a, p_b) + p_a


def to_relative_state(state, layout):
    """Absolute state (..., D) -> model input: left hand and head relative to the right hand."""
    check_layout(layout)
    x, out_dtype = _as_float64(state, "state")
    R, p, grip = unpack_ee(x, layout, label="state")
    R_WR, p_WR = R[..., 1, :, :], p[..., 1, :]
    R_RL, p_RL = _inv_times(R_WR, p_WR, R[..., 0, :, :], p[..., 0, :])
    R_RH, p_RH = _inv_times(R_WR, p_WR, R[..., 2, :, :], p[..., 2, :])
    R_out = np.stack([R_RL, R_WR, R_RH], axis=-3)
    p_out = np.stack([p_RL, p_WR, p_RH], axis=-2)
    return _with_ee(x, pack_ee(R_out, p_out, grip, layout), out_dtype)


def from_relative_state(state_rel, layout):
    """Exact inverse of to_relative_state: X_WL = X_WR X_RL, X_WH = X_WR X_RH."""
    check_layout(layout)
    x, out_dtype = _as_float64(state_rel, "state")
    R, p, grip = unpack_ee(x, layout, label="state")
    R_WR, p_WR = R[..., 1, :, :], p[..., 1, :]
    R_WL, p_WL = _times(R_WR, p_WR, R[..., 0, :, :], p[..., 0, :])
    R_WH, p_WH = _times(R_WR, p_WR, R[..., 2, :, :], p[..., 2, :])
    R_out = np.stack([R_WL, R_WR, R_WH], axis=-3)
    p_out = np.stack([p_WL, p_WR, p_WH], axis=-2)
    return _with_ee(x, pack_ee(R_out, p_out, grip, layout), out_dtype)


def _unpack_chunk_and_now(actions, state, layout):
    check_layout(layout)
    a, out_dtype = _as_float64(actions, "actions")
    if a.ndim < 2:
        raise EgoMIMathError(f"actions: expected shape (..., H, D) with D >= {EE_DIM}, "
                             f"found {a.shape}")
    s, _ = _as_float64(state, "state")
    if s.shape[:-1] != a.shape[:-2]:
        raise EgoMIMathError(f"actions {a.shape} and state {s.shape}: leading shapes differ "
                             f"(need actions (..., H, D) with state (..., D))")
    # The C++ order: the chunk is validated first, then the observation.
    chunk = unpack_ee(a, layout, label="chunk row")
    try:
        R_n, p_n, _ = unpack_ee(s, layout, label="state")
    except EgoMIMathError as e:
        raise EgoMIMathError(f"observation (now): {e}") from None
    # Insert the step axis so that "now" broadcasts over the H steps.
    return a, out_dtype, chunk, R_n[..., None, :, :, :], p_n[..., None, :, :]


def actions_to_relative(actions, state, layout):
    """Absolute chunk (..., H, D) -> each step relative to the same end-effector's pose in
    the ABSOLUTE state (..., D); grips copied (absolute)."""
    a, out_dtype, (R_k, p_k, grip), R_now, p_now = _unpack_chunk_and_now(actions, state, layout)
    R_rel, p_rel = _inv_times(R_now, p_now, R_k, p_k)
    return _with_ee(a, pack_ee(R_rel, p_rel, grip, layout), out_dtype)


def actions_to_absolute(actions_rel, state, layout):
    """Exact inverse of actions_to_relative: X_E_k = X_E_now X_rel_k, with the ABSOLUTE
    state (..., D) (use from_relative_state first when you hold the model input)."""
    a, out_dtype, (R_k, p_k, grip), R_now, p_now = _unpack_chunk_and_now(
        actions_rel, state, layout)
    R_abs, p_abs = _times(R_now, p_now, R_k, p_k)
    return _with_ee(a, pack_ee(R_abs, p_abs, grip, layout), out_dtype)
