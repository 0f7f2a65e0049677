"""EgoMIMathError: bad input to the EgoMI pose math (NaN, degenerate rot6d, wrong shape).

The Python twin of the C++ ``egomi::math::MathError`` (services/math/math_error.hpp); the
messages are the same text, e.g. ``chunk row 3: ee_vector: non-finite value at index 19
(right grip)``. It derives from ValueError so openpi's data loader reports it as bad data.
"""


class EgoMIMathError(ValueError):
    """Bad input to an egomi_openpi routine; the message names the routine and the value."""
