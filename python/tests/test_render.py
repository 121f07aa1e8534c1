"""sleight.render and sleight.Renderer: a pose to numpy arrays."""
import os
import threading

import numpy as np
import pytest

import sleight


def test_outputs_have_the_documented_shapes_and_types():
    r = sleight.render(letter="a", width=160, height=120, outputs=("color", "grey", "mask", "depth", "labels"))
    assert r["color"].shape == (120, 160, 3) and r["color"].dtype == np.uint8
    for name in ("grey", "mask", "labels"):
        assert r[name].shape == (120, 160) and r[name].dtype == np.uint8
    assert r["depth"].shape == (120, 160) and r["depth"].dtype == np.float32
    assert r["landmarks_px"].shape == (21, 2) and r["landmarks_m"].shape == (21, 3)
    assert list(r["pose"]) == sleight.pose_names()


def test_only_the_requested_outputs_come_back():
    r = sleight.render(outputs=["mask"])
    assert "mask" in r and not {"color", "grey", "depth", "labels"} & set(r)


def test_mask_depth_colour_and_labels_agree():
    r = sleight.render(letter="5")
    on = r["mask"] == 255
    assert 2000 < on.sum() < on.size / 2
    assert set(np.unique(r["mask"])) == {0, 255}
    assert np.isfinite(r["depth"][on]).all() and np.isinf(r["depth"][~on]).all()
    # Metres along the view: about the camera's distance from the palm.
    assert 0.45 < np.median(r["depth"][on]) < 0.65
    assert (r["color"][~on] == 0).all() and r["color"][on].mean() > 60
    assert (r["labels"][~on] == 0).all() and (r["labels"][on] > 0).all()
    assert r["labels"].max() < len(sleight.part_names()) == 17


def test_keypoints_fall_on_the_hand():
    r = sleight.render(letter="5")
    u, v = np.round(r["landmarks_px"]).astype(int).T
    assert ((u >= 0) & (u < 256) & (v >= 0) & (v < 256)).all()
    on = r["mask"][v, u] == 255
    assert on.sum() >= 18  # a fingertip's point may sit on the silhouette's edge
    assert (r["landmarks_m"][:, 2] < 0).all()  # in front of the camera, which looks down -Z
    assert len(sleight.landmark_names()) == 21


def test_left_hand_is_the_mirror_of_the_right():
    right = sleight.render(letter="5", side="right", outputs=["mask"])["mask"] > 0
    left = sleight.render(letter="5", side="left", outputs=["mask"])["mask"] > 0
    mirrored = left[:, ::-1]
    iou = (right & mirrored).sum() / (right | mirrored).sum()
    assert iou > 0.8
    assert (right != left).sum() > 0.2 * right.sum()  # not the same image


def test_a_pose_by_name_by_array_and_by_letter_are_one_pose():
    names = sleight.pose_names()
    a = sleight.letter_pose("a")
    by_letter = sleight.render(letter="a", outputs=["mask"])["mask"]
    by_dict = sleight.render(a, outputs=["mask"])["mask"]
    by_array = sleight.render(np.array([a[n] for n in names]), outputs=["mask"])["mask"]
    assert (by_letter == by_dict).all() and (by_dict == by_array).all()
    bent = sleight.render({"index_pip_flex": 80}, outputs=["mask"])["mask"]
    assert (bent != sleight.render(outputs=["mask"])["mask"]).any()
    # A dict on top of a letter changes only what it names.
    turned = sleight.render({"yaw": np.int64(30)}, letter="a")["pose"]  # numpy scalars are numbers
    assert turned["yaw"] == 30 and turned["index_mcp_flex"] == a["index_mcp_flex"]


def test_camera_shape_texture_and_profile_change_the_image():
    base = sleight.render(letter="5", outputs=["mask"])["mask"]
    assert (sleight.render(letter="5", yaw=40, outputs=["mask"])["mask"] != base).any()
    assert sleight.render(letter="5", distance=1.1, outputs=["mask"])["mask"].sum() < base.sum() / 2
    wide = sleight.render(letter="5", shape={"palm_width": 1.3, "finger_length": [1, 1.2, 1.2, 1.2, 1]},
                          outputs=["mask"])["mask"]
    assert wide.sum() > base.sum()
    green = np.zeros((64, 64, 3), np.uint8)
    green[..., 1] = 200
    colour = sleight.render(letter="5", texture=green)["color"]
    on = base == 255
    assert colour[on][:, 1].mean() > 3 * colour[on][:, 0].mean()


def test_a_renderer_is_reused_and_bound_to_its_thread():
    renderer = sleight.Renderer("left")
    assert renderer.side == "left"
    first = renderer.render(letter="y", width=96, height=96)
    again = renderer.render(letter="y", width=96, height=96)
    assert (first["color"] == again["color"]).all()
    assert (first["mask"] == sleight.render(letter="y", side="left", width=96, height=96)["mask"]).all()
    errors, masks = [], []

    def elsewhere():
        try:
            renderer.render()
        except sleight.ResourceError as e:
            errors.append(str(e))
        masks.append(sleight.render(letter="y", side="left", width=96, height=96)["mask"])  # its own renderer

    thread = threading.Thread(target=elsewhere)
    thread.start()
    thread.join()
    assert errors and "thread" in errors[0]
    assert (masks[0] == first["mask"]).all()


def test_names():
    assert len(sleight.pose_names()) == 26 and sleight.pose_names()[:6] == ["tx", "ty", "tz", "yaw", "pitch", "roll"]
    assert len(sleight.letters()) == 24 and "j" not in sleight.letters()
    assert {"a", "5", "fist"} <= set(sleight.library())
    assert len(sleight.value_names()) == 52


def test_finds_its_assets_without_sleight_assets():
    """The module in the build tree, run by a python3 outside it, finds the
    checkout's rig with SLEIGHT_ASSETS unset (the README's example)."""
    import subprocess
    import sys
    env = {k: v for k, v in os.environ.items() if k != "SLEIGHT_ASSETS"}
    env["PYTHONPATH"] = os.path.dirname(sleight.__file__)
    code = "import sleight; print(int((sleight.render(letter='a', width=64, height=64)['mask'] > 0).sum()))"
    result = subprocess.run([sys.executable, "-c", code], env=env, cwd="/", capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert int(result.stdout) > 100
