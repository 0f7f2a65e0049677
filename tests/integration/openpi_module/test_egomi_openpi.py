"""Unit tests of the egomi_openpi package on its own (numpy only, no openpi, no C++).

Run: PYTHONPATH=policy_gateway/python /usr/bin/python3 test_egomi_openpi.py
(ctest: openpi_module_python_unit, label unit; exit 77 = skipped when numpy is missing).
The comparison with the C++ implementation is openpi_module_test.cpp.
"""

import dataclasses
import sys
import unittest

try:
    import numpy as np
except ImportError:
    print("SKIP: /usr/bin/python3 lacks numpy (apt install python3-numpy)")
    sys.exit(77)

import egomi_openpi as eo
from egomi_openpi import ee_vector

SEED = 4242
LAYOUTS = ("columns", "rows")


def random_rotations(rng, n):
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    x, y, z, w = q.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], -2)


def random_vectors(rng, n, layout):
    """n random absolute 29-D vectors, and their (R, p, grip)."""
    R = random_rotations(rng, 3 * n).reshape(n, 3, 3, 3)
    p = rng.uniform(-1, 1, size=(n, 3, 3))
    grip = rng.uniform(0, 1, size=(n, 2))
    return eo.pack_ee(R, p, grip, layout), (R, p, grip)


def pose(R, p):
    X = np.eye(4)
    X[:3, :3], X[:3, 3] = R, p
    return X


def rz(yaw_rad):
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


class Rot6dTest(unittest.TestCase):
    def setUp(self):
        self.rng = np.random.default_rng(SEED)

    def test_round_trip_in_both_layouts(self):
        R = random_rotations(self.rng, 200)
        for layout in LAYOUTS:
            np.testing.assert_allclose(eo.decode_rot6d(eo.encode_rot6d(R, layout), layout), R,
                                       atol=1e-12)

    def test_rows_layout_holds_the_rows(self):
        R = random_rotations(self.rng, 1)[0]
        np.testing.assert_array_equal(eo.encode_rot6d(R, "rows"), np.r_[R[0], R[1]])
        np.testing.assert_array_equal(eo.encode_rot6d(R, "columns"), np.r_[R[:, 0], R[:, 1]])
        # The wrong layout decodes without error to the transpose.
        np.testing.assert_allclose(eo.decode_rot6d(eo.encode_rot6d(R, "rows"), "columns"), R.T,
                                   atol=1e-12)

    def test_scaled_skewed_input_decodes_to_a_rotation(self):
        v = self.rng.normal(size=(500, 6))
        for layout in LAYOUTS:
            R = eo.decode_rot6d(v, layout)
            identity = np.broadcast_to(np.eye(3), R.shape)
            np.testing.assert_allclose(R @ np.swapaxes(R, -1, -2), identity, atol=1e-12)
            np.testing.assert_allclose(np.linalg.det(R), 1.0, atol=1e-12)
            first = R[..., :, 0] if layout == "columns" else R[..., 0, :]
            np.testing.assert_allclose(first, v[:, :3] / np.linalg.norm(v[:, :3], axis=-1)[:, None],
                                       atol=1e-12)

    def test_degenerate_input_is_rejected_with_the_reason(self):
        cases = {
            "first vector too short (|a1| = 0)": [0, 0, 0, 0, 1, 0],
            "second vector too short (|a2| = 1e-12)": [1, 0, 0, 1e-12, 0, 0],
            "second vector parallel to first (|cross| = 0)": [2, 0, 0, 3, 0, 0],
            "non-finite input": [1, 0, 0, 0, np.nan, 0],
        }
        for reason, v in cases.items():
            with self.assertRaisesRegex(eo.EgoMIMathError, "^rot6d: " + reason.replace("|", r"\|")
                                        .replace("(", r"\(").replace(")", r"\)")):
                eo.decode_rot6d(np.array(v, dtype=float))

    def test_batch_error_names_the_index(self):
        v = np.tile([1.0, 0, 0, 0, 1, 0], (4, 1))
        v[2, 3:] = v[2, :3]
        with self.assertRaisesRegex(eo.EgoMIMathError, r"at index \(2,\)"):
            eo.decode_rot6d(v)

    def test_unknown_layout_is_rejected(self):
        with self.assertRaisesRegex(eo.EgoMIMathError,
                                    "expected 'columns' or 'rows', found 'cols'"):
            eo.encode_rot6d(np.eye(3), "cols")


class EeVectorTest(unittest.TestCase):
    def test_pack_unpack_round_trip_and_layout_of_fields(self):
        rng = np.random.default_rng(SEED)
        for layout in LAYOUTS:
            v, (R, p, grip) = random_vectors(rng, 20, layout)
            self.assertEqual(v.shape, (20, 29))
            np.testing.assert_array_equal(v[:, 6:9], p[:, 0])
            np.testing.assert_array_equal(v[:, 19], grip[:, 1])
            np.testing.assert_array_equal(v[:, 26:29], p[:, 2])
            R2, p2, grip2 = eo.unpack_ee(v, layout)
            np.testing.assert_allclose(R2, R, atol=1e-12)
            np.testing.assert_array_equal(p2, p)
            np.testing.assert_array_equal(grip2, grip)

    def test_field_names_match_the_cpp_table(self):
        names = [eo.field_name(i) for i in (0, 5, 6, 9, 10, 16, 19, 20, 26, 28)]
        self.assertEqual(names, ["left rot6d", "left rot6d", "left position", "left grip",
                                 "right rot6d", "right position", "right grip", "head rot6d",
                                 "head position", "head position"])

    def test_pack_rejects_non_finite_naming_the_field(self):
        R = np.broadcast_to(np.eye(3), (3, 3, 3)).copy()
        with self.assertRaisesRegex(eo.EgoMIMathError, "pack_ee: non-finite right grip"):
            eo.pack_ee(R, np.zeros((3, 3)), np.array([0.0, np.nan]))


class RelativeTest(unittest.TestCase):
    def setUp(self):
        self.rng = np.random.default_rng(SEED)

    def test_state_is_relative_to_the_right_hand(self):
        for layout in LAYOUTS:
            v, (R, p, grip) = random_vectors(self.rng, 1, layout)
            rel = eo.to_relative_state(v[0], layout)
            R_rel, p_rel, grip_rel = eo.unpack_ee(rel, layout)
            X_WR = pose(R[0, 1], p[0, 1])
            for e in (0, 2):  # left, head
                X_RE = np.linalg.inv(X_WR) @ pose(R[0, e], p[0, e])
                np.testing.assert_allclose(pose(R_rel[e], p_rel[e]), X_RE, atol=1e-12)
            np.testing.assert_allclose(rel[10:20], v[0, 10:20], atol=1e-12)  # right unchanged
            np.testing.assert_array_equal(grip_rel, grip[0])

    def test_chunk_is_relative_to_each_effector_now(self):
        for layout in LAYOUTS:
            now, (R_n, p_n, _) = random_vectors(self.rng, 1, layout)
            chunk, (R_k, p_k, grip_k) = random_vectors(self.rng, 40, layout)
            chunk[0] = now[0]
            rel = eo.actions_to_relative(chunk, now[0], layout)
            # Step 0 equals now: identity and zero positions, grips stay absolute.
            np.testing.assert_allclose(rel[0, [0, 4, 10, 14, 20, 24]], 1.0, atol=1e-12)
            np.testing.assert_allclose(rel[0, [6, 7, 8, 16, 17, 18, 26, 27, 28]], 0.0, atol=1e-12)
            np.testing.assert_array_equal(rel[:, [9, 19]], chunk[:, [9, 19]])
            R_rel, p_rel, _ = eo.unpack_ee(rel, layout)
            for k in (5, 39):
                for e in range(3):
                    want = np.linalg.inv(pose(R_n[0, e], p_n[0, e])) @ pose(R_k[k, e], p_k[k, e])
                    np.testing.assert_allclose(pose(R_rel[k, e], p_rel[k, e]), want, atol=1e-12)

    def test_inverses_give_the_input(self):
        for layout in LAYOUTS:
            states, _ = random_vectors(self.rng, 100, layout)
            back = eo.from_relative_state(eo.to_relative_state(states, layout), layout)
            np.testing.assert_allclose(back, states, atol=1e-12)
            chunk, _ = random_vectors(self.rng, 40, layout)
            rel = eo.actions_to_relative(chunk, states[0], layout)
            np.testing.assert_allclose(eo.actions_to_absolute(rel, states[0], layout), chunk,
                                       atol=1e-12)

    def test_yaw_wrap_gives_small_relative_turns(self):
        R = np.stack([rz(np.deg2rad(179.0)), rz(np.deg2rad(-179.0)), rz(np.deg2rad(179.5))])
        now = eo.pack_ee(R, np.zeros((3, 3)), np.zeros(2))
        R2 = np.stack([rz(np.deg2rad(-179.0)), rz(np.deg2rad(179.0)), rz(np.deg2rad(-179.5))])
        step = eo.pack_ee(R2, np.zeros((3, 3)), np.zeros(2))
        R_rel, _, _ = eo.unpack_ee(eo.actions_to_relative(step[None], now, "columns"), "columns")
        yaws = np.rad2deg(np.arctan2(R_rel[0, :, 1, 0], R_rel[0, :, 0, 0]))
        np.testing.assert_allclose(yaws, [2.0, -2.0, 1.0], atol=1e-9)

    def test_dtype_padding_and_batch_dims(self):
        layout = "rows"
        states, _ = random_vectors(self.rng, 4, layout)
        chunks = np.stack([random_vectors(self.rng, 40, layout)[0] for _ in range(4)])
        pad_s = np.concatenate([states, self.rng.normal(size=(4, 3))], -1).astype(np.float32)
        pad_c = np.concatenate([chunks, self.rng.normal(size=(4, 40, 3))], -1).astype(np.float32)
        rel_s = eo.to_relative_state(pad_s, layout)
        rel_c = eo.actions_to_relative(pad_c, pad_s, layout)
        self.assertEqual((rel_s.dtype, rel_s.shape), (np.float32, (4, 32)))
        self.assertEqual((rel_c.dtype, rel_c.shape), (np.float32, (4, 40, 32)))
        np.testing.assert_array_equal(rel_s[:, 29:], pad_s[:, 29:])
        np.testing.assert_array_equal(rel_c[..., 29:], pad_c[..., 29:])
        for b in range(4):  # a batch is the same as one sample at a time
            one = eo.actions_to_relative(pad_c[b], pad_s[b], layout)
            np.testing.assert_array_equal(rel_c[b], one)
        self.assertEqual(eo.to_relative_state(states[0].tolist(), layout).dtype, np.float64)

    def test_non_finite_input_names_the_index(self):
        layout = "columns"
        states, _ = random_vectors(self.rng, 1, layout)
        chunk, _ = random_vectors(self.rng, 40, layout)
        bad = states[0].copy()
        bad[19] = np.nan
        with self.assertRaisesRegex(eo.EgoMIMathError,
                                    r"^ee_vector: non-finite value at index 19 \(right grip\)$"):
            eo.to_relative_state(bad, layout)
        with self.assertRaisesRegex(eo.EgoMIMathError, r"^observation \(now\): ee_vector: "
                                    r"non-finite value at index 19"):
            eo.actions_to_relative(chunk, bad, layout)
        bad_chunk = chunk.copy()
        bad_chunk[7, 27] = np.inf
        with self.assertRaisesRegex(eo.EgoMIMathError, r"^chunk row 7: ee_vector: non-finite "
                                    r"value at index 27 \(head position\)$"):
            eo.actions_to_relative(bad_chunk, states[0], layout)
        degenerate = states[0].copy()
        degenerate[20:26] = 0.0
        with self.assertRaisesRegex(eo.EgoMIMathError, r"^ee_vector: head: rot6d: first vector"):
            eo.to_relative_state(degenerate, layout)

    def test_wrong_shapes_are_rejected(self):
        with self.assertRaisesRegex(eo.EgoMIMathError, r"state: expected shape \(\.\.\., D\) "
                                    r"with D >= 29, found \(14,\)"):
            eo.to_relative_state(np.zeros(14), "columns")
        state = eo.pack_ee(np.broadcast_to(np.eye(3), (3, 3, 3)), np.zeros((3, 3)), np.zeros(2))
        with self.assertRaisesRegex(eo.EgoMIMathError, r"actions: expected shape \(\.\.\., H, D\)"):
            eo.actions_to_relative(state, state, "columns")
        with self.assertRaisesRegex(eo.EgoMIMathError, "leading shapes differ"):
            eo.actions_to_relative(np.tile(state, (2, 40, 1)), state, "columns")
        with self.assertRaisesRegex(eo.EgoMIMathError, "expected a numeric array"):
            eo.to_relative_state(np.array(["a"] * 29), "columns")


class TransformsTest(unittest.TestCase):
    def setUp(self):
        self.rng = np.random.default_rng(SEED)

    def sample(self, layout):
        state, _ = random_vectors(self.rng, 1, layout)
        chunk, _ = random_vectors(self.rng, 40, layout)
        return {"state": state[0].astype(np.float32), "actions": chunk.astype(np.float32),
                "prompt": "fold the towel"}

    def test_relative_inputs_use_the_absolute_state_for_the_chunk(self):
        for layout in LAYOUTS:
            data = self.sample(layout)
            original = {k: np.copy(v) for k, v in data.items()}
            out = eo.EgoMIRelativeInputs(layout=layout)(data)
            np.testing.assert_array_equal(
                out["actions"], eo.actions_to_relative(data["actions"], data["state"], layout))
            np.testing.assert_array_equal(out["state"], eo.to_relative_state(data["state"], layout))
            # The wrong order (chunk relative to the already relative state) differs.
            wrong = eo.actions_to_relative(data["actions"], out["state"], layout)
            self.assertGreater(np.abs(wrong - out["actions"]).max(), 1e-3)
            self.assertEqual(out["prompt"], "fold the towel")
            for k, v in original.items():  # the input sample is not modified
                np.testing.assert_array_equal(data[k], v)

    def test_absolute_actions_invert_relative_inputs(self):
        for layout in LAYOUTS:
            data = self.sample(layout)
            rel = eo.EgoMIRelativeInputs(layout=layout)(data)
            back = eo.EgoMIAbsoluteActions(layout=layout)(rel)  # state is the relative one
            np.testing.assert_allclose(back["actions"], data["actions"], atol=1e-5)
            absolute = eo.EgoMIAbsoluteActions(layout=layout, state_is_relative=False)(
                {"state": data["state"], "actions": rel["actions"]})
            np.testing.assert_allclose(absolute["actions"], data["actions"], atol=1e-5)

    def test_missing_actions_is_an_error_unless_allowed(self):
        data = self.sample("columns")
        del data["actions"]
        # A served request has no actions: misplaced in data_transforms, it must fail loudly.
        with self.assertRaisesRegex(eo.EgoMIMathError, "no 'actions' in the sample: this is a "
                                    "served request.*belongs in repack_transforms"):
            eo.EgoMIRelativeInputs()(data)
        out = eo.EgoMIRelativeInputs(require_actions=False)(data)
        self.assertNotIn("actions", out)
        np.testing.assert_array_equal(out["state"], eo.to_relative_state(data["state"], "columns"))
        self.assertIs(eo.EgoMIAbsoluteActions()(data), data)
        with self.assertRaisesRegex(eo.EgoMIMathError,
                                    "EgoMIRelativeInputs: no 'observation/state'"):
            eo.EgoMIRelativeInputs(state_key="observation/state")(data)

    def test_custom_keys_layout_check_and_frozen(self):
        data = self.sample("rows")
        out = eo.EgoMIRelativeInputs("rows", state_key="s", actions_key="a")(
            {"s": data["state"], "a": data["actions"]})
        np.testing.assert_array_equal(out["s"], eo.to_relative_state(data["state"], "rows"))
        with self.assertRaisesRegex(eo.EgoMIMathError, "found 'row'"):
            eo.EgoMIRelativeInputs(layout="row")
        with self.assertRaises(dataclasses.FrozenInstanceError):
            eo.EgoMIRelativeInputs().layout = "rows"

    def test_openpi_like_pipeline_round_trip(self):
        # Training side: repacked sample -> relative -> model input, padded to 32 as π0 does.
        # Serving side: model output (relative, padded) -> absolute -> 29-D.
        layout = "columns"
        data = self.sample(layout)
        images = {"cam_high": self.rng.uniform(size=(3, 224, 224)).astype(np.float32),
                  "cam_left_wrist": np.zeros((3, 224, 224), np.uint8)}
        data["images"] = images
        model_in = eo.EgoMIInputs()(eo.EgoMIRelativeInputs(layout)(data))
        self.assertEqual(sorted(model_in), ["actions", "image", "image_mask", "prompt", "state"])
        state_32 = np.pad(model_in["state"], (0, 3))
        actions_32 = np.pad(model_in["actions"], ((0, 0), (0, 3)))
        out = eo.EgoMIOutputs()(eo.EgoMIAbsoluteActions(layout)(
            {"state": state_32, "actions": actions_32}))
        self.assertEqual(out["actions"].shape, (40, 29))
        np.testing.assert_allclose(out["actions"], data["actions"], atol=1e-5)


class DatasetMetaTest(unittest.TestCase):
    def test_layout_from_info_json(self):
        self.assertEqual(eo.rot6d_layout_from_info({"egomi": {"rot6d_layout": "rows"}}), "rows")
        self.assertEqual(eo.rot6d_layout_from_info({"egomi.rot6d_layout": "columns"}), "columns")
        with self.assertRaisesRegex(eo.EgoMIMathError, "no egomi.rot6d_layout"):
            eo.rot6d_layout_from_info({"codebase_version": "v2.1"})
        with self.assertRaisesRegex(eo.EgoMIMathError, "found 'cols'"):
            eo.rot6d_layout_from_info({"egomi": {"rot6d_layout": "cols"}})

    def test_mismatch_is_an_error(self):
        info = {"egomi": {"rot6d_layout": "rows"}}
        eo.check_dataset_layout(info, "rows")
        with self.assertRaisesRegex(eo.EgoMIMathError, "is 'rows' but the config says 'columns'"):
            eo.check_dataset_layout(info, "columns")


class PolicyIoTest(unittest.TestCase):
    def test_images_become_hwc_uint8_with_masks(self):
        head = np.full((3, 4, 6), 0.5, np.float32)
        wrist = np.zeros((4, 6, 3), np.uint8)
        wrist[..., 0] = 200
        out = eo.EgoMIInputs()({"state": np.zeros(29), "prompt": b"pick",
                                "images": {"cam_high": head, "cam_right_wrist": wrist}})
        self.assertEqual(out["image"]["base_0_rgb"].shape, (4, 6, 3))
        self.assertEqual(out["image"]["base_0_rgb"].dtype, np.uint8)
        self.assertEqual(int(out["image"]["base_0_rgb"][0, 0, 0]), 128)
        np.testing.assert_array_equal(out["image"]["right_wrist_0_rgb"], wrist)
        np.testing.assert_array_equal(out["image"]["left_wrist_0_rgb"], 0)
        self.assertEqual({k: bool(v) for k, v in out["image_mask"].items()},
                         {"base_0_rgb": True, "left_wrist_0_rgb": False, "right_wrist_0_rgb": True})
        self.assertEqual(out["prompt"], "pick")
        self.assertNotIn("actions", out)

    def test_missing_head_camera_is_an_error(self):
        with self.assertRaisesRegex(eo.EgoMIMathError, "head camera 'cam_high' missing"):
            eo.EgoMIInputs()({"state": np.zeros(29),
                              "images": {"cam_left_wrist": np.zeros((3, 2, 2))}})
        with self.assertRaisesRegex(eo.EgoMIMathError, r"found \(2, 2\)"):
            eo.EgoMIInputs()({"state": np.zeros(29), "images": {"cam_high": np.zeros((2, 2))}})

    def test_outputs_keep_29_dimensions(self):
        out = eo.EgoMIOutputs()({"state": np.zeros(32), "actions": np.ones((50, 32))})
        self.assertEqual(list(out), ["actions"])
        self.assertEqual(out["actions"].shape, (50, 29))


if __name__ == "__main__":
    print(f"egomi_openpi unit tests, seed {SEED}")
    unittest.main(verbosity=2)
