#!/usr/bin/python3
"""Round trip of dataset rows through the openpi module (called by convert_process_test).

Each case is a state (29) and a 40-step action chunk read from a converted dataset, in the
absolute base frame. EgoMIRelativeInputs (the training-time transform) makes both relative;
EgoMIAbsoluteActions maps the chunk back with the absolute state: it must give the input.
"""
import json
import sys

import numpy as np

from egomi_openpi import EgoMIAbsoluteActions, EgoMIRelativeInputs, from_relative_state


def main(path):
    cases = json.load(open(path))
    to_rel = EgoMIRelativeInputs(layout="columns")
    for i, case in enumerate(cases):
        state = np.asarray(case["state"], dtype=np.float32)
        actions = np.asarray(case["actions"], dtype=np.float32)
        rel = to_rel({"state": state, "actions": actions})
        # Step 0 of the relative chunk is the identity pose for every end-effector.
        step0 = rel["actions"][0]
        for r6, p in ((0, 6), (10, 16), (20, 26)):
            np.testing.assert_allclose(step0[r6:r6 + 6], [1, 0, 0, 0, 1, 0], atol=1e-5)
            np.testing.assert_allclose(step0[p:p + 3], [0, 0, 0], atol=1e-5)
        back_state = from_relative_state(rel["state"], "columns")
        np.testing.assert_allclose(back_state, state, atol=1e-5, err_msg=f"case {i} state")
        absolute = EgoMIAbsoluteActions(layout="columns", state_is_relative=True)(
            {"state": rel["state"], "actions": rel["actions"]})
        np.testing.assert_allclose(absolute["actions"], actions, atol=1e-5, err_msg=f"case {i} actions")
    print(f"{len(cases)} cases round-tripped")


if __name__ == "__main__":
    main(sys.argv[1])
