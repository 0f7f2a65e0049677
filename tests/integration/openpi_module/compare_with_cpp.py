"""Evaluates the cases openpi_module_test wrote with the C++ egomi_math, using egomi_openpi.

Usage: compare_with_cpp.py CASES.json RESULTS.json   (PYTHONPATH=policy_gateway/python)

Each case is {"name", "layout", "op", inputs...}; non-finite numbers arrive as the strings
"nan", "inf", "-inf". Each result is {"value": nested lists} or {"error": message} for an
EgoMIMathError; the C++ test compares them with its own results.
"""

import json
import sys

import numpy as np

import egomi_openpi as eo


def arr(x):
    return np.array(x, dtype=np.float64)  # also parses "nan" / "inf"


OPS = {
    "to_relative_state": lambda c: eo.to_relative_state(arr(c["state"]), c["layout"]),
    "from_relative_state": lambda c: eo.from_relative_state(arr(c["state"]), c["layout"]),
    "actions_to_relative": lambda c: eo.actions_to_relative(
        arr(c["actions"]), arr(c["state"]), c["layout"]),
    "actions_to_absolute": lambda c: eo.actions_to_absolute(
        arr(c["actions"]), arr(c["state"]), c["layout"]),
    "decode_rot6d": lambda c: eo.decode_rot6d(arr(c["v"]), c["layout"]),
    "state_round_trip": lambda c: eo.from_relative_state(
        eo.to_relative_state(arr(c["state"]), c["layout"]), c["layout"]),
    "actions_round_trip": lambda c: eo.actions_to_absolute(
        eo.actions_to_relative(arr(c["actions"]), arr(c["state"]), c["layout"]),
        arr(c["state"]), c["layout"]),
}


def evaluate(case):
    try:
        return {"value": OPS[case["op"]](case).tolist()}
    except eo.EgoMIMathError as e:
        return {"error": str(e)}


def main(argv):
    if len(argv) != 3:
        print("usage: compare_with_cpp.py CASES.json RESULTS.json", file=sys.stderr)
        return 2
    with open(argv[1]) as f:
        cases = json.load(f)["cases"]
    with open(argv[2], "w") as f:
        json.dump({"results": [evaluate(c) for c in cases]}, f)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
