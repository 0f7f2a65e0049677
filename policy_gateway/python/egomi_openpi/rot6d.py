"""The 6-D rotation of Zhou et al. (CVPR 2019) in EgoMI's two layouts, vectorised with numpy.

Mirrors services/math/rot6d.hpp exactly (same Gram-Schmidt, same tolerance, same messages):

    layout     v[0:3]    v[3:6]    decode places b1, b2, b3 as
    columns    R[:, 0]   R[:, 1]   columns of R   (the default)
    rows       R[0, :]   R[1, :]   rows of R

Decoding with the wrong layout does not fail: it returns R^T. The layout must therefore be
the one named in the dataset's meta/info.json (egomi.rot6d_layout) and in the gateway's
configuration (rot6d_layout).

All functions take any leading batch shape: R is (..., 3, 3), v is (..., 6). They compute
in float64.
"""

import numpy as np

from .errors import EgoMIMathError

LAYOUTS = ("columns", "rows")
DEFAULT_LAYOUT = "columns"

# Decoding rejects |a1| or |a2| below this, and a sine of the angle between them below it
# (kRot6dDegenerateTolerance in C++).
DEGENERATE_TOLERANCE = 1e-9

# Fault codes of decode_with_faults, in the order the C++ decoder tests them.
FAULT_NONE, FAULT_NON_FINITE, FAULT_FIRST_SHORT, FAULT_SECOND_SHORT, FAULT_PARALLEL = range(5)


def check_layout(layout):
    """Returns layout if it is 'columns' or 'rows'; raises EgoMIMathError naming it otherwise."""
    if layout not in LAYOUTS:
        raise EgoMIMathError(f"rot6d_layout: expected 'columns' or 'rows', found '{layout}'")
    return layout


def encode_rot6d(R, layout=DEFAULT_LAYOUT):
    """(..., 3, 3) rotation matrices -> (..., 6): the first two columns or rows of R."""
    check_layout(layout)
    R = np.asarray(R, dtype=np.float64)
    if layout == "columns":
        return np.concatenate([R[..., :, 0], R[..., :, 1]], axis=-1)
    return np.concatenate([R[..., 0, :], R[..., 1, :]], axis=-1)


def decode_with_faults(v, layout=DEFAULT_LAYOUT):
    """Gram-Schmidt decode without raising.

    Returns (R, fault, measure): R (..., 3, 3) (identity where the input is rejected),
    fault (...) one of the FAULT_* codes, measure (...) the offending length or sine.
    """
    check_layout(layout)
    v = np.asarray(v, dtype=np.float64)
    shape = v.shape[:-1]
    fault = np.full(shape, FAULT_NONE, dtype=np.int8)
    measure = np.zeros(shape)
    finite = np.all(np.isfinite(v), axis=-1)
    fault[~finite] = FAULT_NON_FINITE
    # Rejected inputs are replaced by the identity's rot6d so that no NaN spreads.
    v = np.where(finite[..., None], v, np.array([1.0, 0, 0, 0, 1.0, 0]))
    a1, a2 = v[..., 0:3], v[..., 3:6]
    n1 = np.linalg.norm(a1, axis=-1)
    n2 = np.linalg.norm(a2, axis=-1)
    first_short = (fault == FAULT_NONE) & (n1 < DEGENERATE_TOLERANCE)
    fault[first_short], measure[first_short] = FAULT_FIRST_SHORT, n1[first_short]
    second_short = (fault == FAULT_NONE) & (n2 < DEGENERATE_TOLERANCE)
    fault[second_short], measure[second_short] = FAULT_SECOND_SHORT, n2[second_short]
    ok = fault == FAULT_NONE
    a1 = np.where(ok[..., None], a1, [1.0, 0, 0])
    a2 = np.where(ok[..., None], a2, [0, 1.0, 0])
    b1 = a1 / np.where(ok, n1, 1.0)[..., None]
    sine = np.linalg.norm(np.cross(b1, a2), axis=-1) / np.where(ok, n2, 1.0)
    parallel = ok & (sine < DEGENERATE_TOLERANCE)
    fault[parallel], measure[parallel] = FAULT_PARALLEL, sine[parallel]
    ok = fault == FAULT_NONE
    b1 = np.where(ok[..., None], b1, [1.0, 0, 0])
    a2 = np.where(ok[..., None], a2, [0, 1.0, 0])
    b2 = a2 - np.sum(b1 * a2, axis=-1, keepdims=True) * b1
    b2 = b2 - np.sum(b1 * b2, axis=-1, keepdims=True) * b1  # "twice is enough"
    b2 = b2 / np.linalg.norm(b2, axis=-1, keepdims=True)
    b3 = np.cross(b1, b2)
    R = np.stack([b1, b2, b3], axis=-1 if layout == "columns" else -2)
    return R, fault, measure


def fault_message(fault, measure):
    """The C++ decoder's message for one fault, e.g. 'rot6d: first vector too short (...)'."""
    what = {
        FAULT_NON_FINITE: "non-finite input",
        FAULT_FIRST_SHORT: f"first vector too short (|a1| = {measure:g})",
        FAULT_SECOND_SHORT: f"second vector too short (|a2| = {measure:g})",
        FAULT_PARALLEL: f"second vector parallel to first (|cross| = {measure:g})",
    }[int(fault)]
    return f"rot6d: {what}; tolerance {DEGENERATE_TOLERANCE:g}"


def decode_rot6d(v, layout=DEFAULT_LAYOUT):
    """(..., 6) -> (..., 3, 3) orthonormal, det +1, by Gram-Schmidt.

    b1 = a1/|a1|, b2 = normalize(a2 - (b1.a2) b1) (re-orthogonalized once more), b3 = b1 x b2.
    Raises EgoMIMathError on a non-finite input, a short a1 or a2, or a2 parallel to a1; for
    a batch the message names the first bad index.
    """
    v = np.asarray(v, dtype=np.float64)
    if v.ndim == 0 or v.shape[-1] != 6:
        raise EgoMIMathError(f"rot6d: expected shape (..., 6), found {v.shape}")
    R, fault, measure = decode_with_faults(v, layout)
    bad = np.argwhere(fault != FAULT_NONE)
    if len(bad):
        index = tuple(int(i) for i in bad[0])
        where = f" at index {index}" if index else ""
        raise EgoMIMathError(fault_message(fault[index], measure[index]) + where)
    return R
