"""The 29-D end-effector vector of the EgoMI policy interface, packed and unpacked with numpy.

Mirrors services/math/ee_vector.hpp:

    index  0-5   6-8   9    10-15  16-18  19   20-25  26-28
    field  r6 L  p3 L  g L  r6 R   p3 R   g R  r6 H   p3 H

L, R, H are the left hand, right hand and head; r6 a rot6d (rot6d.py) in the dataset's
layout, p3 a position in metres, g a gripper closure (0 open .. 1 closed, not clamped).

Unpacked form, for any leading shape (...):
    R_WE  (..., 3, 3, 3)  rotations of L, R, H in that order (axis -3 is the end-effector)
    p_WE  (..., 3, 3)     positions of L, R, H
    grip  (..., 2)        left, right closure
Entries beyond index 28 (openpi pads to 32) are not read here.
"""

import numpy as np

from .errors import EgoMIMathError
from .rot6d import DEFAULT_LAYOUT, FAULT_NONE, decode_with_faults, encode_rot6d, fault_message

LEFT_ROT6D, LEFT_POS, LEFT_GRIP = 0, 6, 9
RIGHT_ROT6D, RIGHT_POS, RIGHT_GRIP = 10, 16, 19
HEAD_ROT6D, HEAD_POS = 20, 26
EE_DIM = 29

EFFECTORS = ("left", "right", "head")
_ROT6D_INDEX = (LEFT_ROT6D, RIGHT_ROT6D, HEAD_ROT6D)
_POS_INDEX = (LEFT_POS, RIGHT_POS, HEAD_POS)


def field_name(index):
    """'left rot6d', 'left position', ... for an index 0..28 (as the C++ messages say)."""
    bounds = [(LEFT_POS, "left rot6d"), (LEFT_GRIP, "left position"),
              (RIGHT_ROT6D, "left grip"), (RIGHT_POS, "right rot6d"),
              (RIGHT_GRIP, "right position"), (HEAD_ROT6D, "right grip"),
              (HEAD_POS, "head rot6d")]
    for bound, name in bounds:
        if index < bound:
            return name
    return "head position"


def check_width(x, name):
    """Raises EgoMIMathError unless x has at least one axis and a last axis of >= 29."""
    if x.ndim == 0 or x.shape[-1] < EE_DIM:
        raise EgoMIMathError(
            f"{name}: expected shape (..., D) with D >= {EE_DIM}, found {x.shape}")


def _row_prefix(label, index):
    if not index:
        return ""
    return f"{label} {index[0] if len(index) == 1 else index}: "


def unpack_ee(v, layout=DEFAULT_LAYOUT, label="row"):
    """(..., D >= 29) -> (R_WE, p_WE, grip), each rotation re-orthonormalized (Gram-Schmidt).

    Raises EgoMIMathError, like the C++ unpack_ee, on a non-finite entry in 0..28
    ("ee_vector: non-finite value at index 19 (right grip)") or a degenerate rot6d
    ("ee_vector: head: rot6d: ..."). For a batch the first bad row (C order) is reported,
    prefixed "<label> <row>: " (the C++ chunk functions say "chunk row 3: ").
    """
    v = np.asarray(v, dtype=np.float64)
    check_width(v, "ee_vector")
    ee = v[..., :EE_DIM]
    rot6d = np.stack([ee[..., i:i + 6] for i in _ROT6D_INDEX], axis=-2)
    R_WE, fault, measure = decode_with_faults(rot6d, layout)
    non_finite = ~np.isfinite(ee)
    bad_row = np.any(non_finite, axis=-1) | np.any(fault != FAULT_NONE, axis=-1)
    if np.any(bad_row):
        row = tuple(int(i) for i in np.argwhere(bad_row)[0])
        prefix = _row_prefix(label, row)
        if np.any(non_finite[row]):
            index = int(np.argmax(non_finite[row]))
            raise EgoMIMathError(f"{prefix}ee_vector: non-finite value at index {index} "
                                 f"({field_name(index)})")
        e = int(np.argmax(fault[row] != FAULT_NONE))
        raise EgoMIMathError(f"{prefix}ee_vector: {EFFECTORS[e]}: "
                             + fault_message(fault[row][e], measure[row][e]))
    p_WE = np.stack([ee[..., i:i + 3] for i in _POS_INDEX], axis=-2)
    grip = ee[..., [LEFT_GRIP, RIGHT_GRIP]]
    return R_WE, p_WE, grip


def pack_ee(R_WE, p_WE, grip, layout=DEFAULT_LAYOUT):
    """(R_WE (..., 3, 3, 3), p_WE (..., 3, 3), grip (..., 2)) -> (..., 29) float64.

    Raises EgoMIMathError on a non-finite pose or grip ("ee_vector: pack_ee: non-finite
    left pose"), checked in the C++ order: left pose, left grip, right pose, right grip, head.
    """
    R_WE, p_WE, grip = (np.asarray(a, dtype=np.float64) for a in (R_WE, p_WE, grip))
    pose_ok = np.all(np.isfinite(R_WE), axis=(-2, -1)) & np.all(np.isfinite(p_WE), axis=-1)
    grip_ok = np.isfinite(grip)
    checks = [(pose_ok[..., 0], "left pose"), (grip_ok[..., 0], "left grip"),
              (pose_ok[..., 1], "right pose"), (grip_ok[..., 1], "right grip"),
              (pose_ok[..., 2], "head pose")]
    for ok, name in checks:
        if not np.all(ok):
            raise EgoMIMathError(f"ee_vector: pack_ee: non-finite {name}")
    r6 = encode_rot6d(R_WE, layout)
    parts = [r6[..., 0, :], p_WE[..., 0, :], grip[..., 0:1],
             r6[..., 1, :], p_WE[..., 1, :], grip[..., 1:2],
             r6[..., 2, :], p_WE[..., 2, :]]
    return np.concatenate(parts, axis=-1)
