"""fit_photo, train, Model.classify and track on real data."""
import json
import os

import numpy as np
import pytest

import sleight
from conftest import LETTERS, VIDEO, shared_file


def test_fit_a_real_open_palm(fitted):
    assert fitted["iou"] > 0.88
    assert fitted["hand"] == "right" and fitted["evaluations"] > 100
    folder = fitted["profile"].path
    for name in ("profile.json", "texture.png", "overlay.png", "mask.png"):
        assert os.path.exists(os.path.join(folder, name)), name
    profile = sleight.Profile(folder)
    assert profile.hand == "right" and abs(profile.iou - fitted["iou"]) < 1e-12
    assert profile.shape == fitted["shape"] and profile.fitted_pose == fitted["pose"]
    assert profile.texture.shape[2] == 3 and profile.texture.dtype == np.uint8
    assert profile.texture_coverage > 0.2


def test_the_profile_renders(fitted):
    r = sleight.render(letter="5", profile=fitted["profile"], outputs=["color", "mask"])
    on = r["mask"] == 255
    # Skin from the photo: red over blue, as skin is.
    assert r["color"][on][:, 0].mean() > r["color"][on][:, 2].mean()


def test_classify_database_samples_and_rendered_photos(model, database, fitted):
    assert model.labels == LETTERS and len(model) == len(database)
    assert model.provenance["database"] == database.path
    sample = database[25]
    exact = model.classify(sample["image"], mask=sample["mask"])
    assert exact["found"] and exact["letter"] == sample["letter"] and exact["distance"] < 1e-3
    for letter in LETTERS:
        photo = sleight.render(letter=letter, profile=fitted["profile"], width=200, height=200,
                               background=(0.5, 0.5, 0.5), outputs=["color"])["color"]
        match = model.classify(photo)
        assert match["found"] and match["letter"] == letter, (letter, match)
    again = sleight.Model(model.path).classify(photo)
    assert again == match


def test_a_small_database_trains_no_default_networks(database, work):
    # The 120-sample database is under the networks' 1,000: the nearest
    # neighbour alone, with the note `sleight train` prints as a warning.
    if sleight.has_silhouette_networks:
        with pytest.warns(UserWarning, match="has 120 samples, fewer than they need"):
            sleight.train(database, work / "small.bin")
    else:
        sleight.train(database, work / "small.bin")
    assert sleight.Model(work / "small.bin").classify(database[0]["image"], mask=database[0]["mask"])["found"]


def test_a_photo_without_a_hand(model):
    match = model.classify(np.full((120, 160, 3), 128, np.uint8))
    assert match["found"] is False and match["letter"] is None and "no hand" in match["reason"]


def test_track_a_real_video(left_track, work):
    frames = left_track["frames"]
    assert len(frames) == 273 and [f["index"] for f in frames] == list(range(273))
    assert sum(f["found"] for f in frames) > 250
    assert sum(f["familiar"] for f in frames) > 100
    assert left_track["hand"] == "left" and left_track["labels"] == ["5", "fist", "c"]
    camera = left_track["camera"]
    assert camera["width"] == left_track["width"] and camera["cx"] == left_track["width"] / 2
    assert camera["cam_from_world"] == [[1.0 if r == c else 0.0 for c in range(4)] for r in range(4)]
    assert {f["letter"] for f in frames if f["familiar"]} <= {"5", "fist", "c"}
    frame = frames[100]
    assert list(frame["params"]) == sleight.pose_names()
    assert len(frame["landmarks_px"]) == 21 and len(frame["landmarks_m"]) == 21
    assert frame["params"]["tz"] < 0  # in front of the camera
    with open(work / "track.json") as f:
        written = json.load(f)
    assert len(written["frames"]) == 273 and written["frames"][100]["letter"] == frame["letter"]
    assert written["version"] == 5 and written["camera"] == camera


@pytest.mark.skipif(not sleight.has_silhouette_networks, reason="built without libtorch")
def test_train_with_a_silhouette_network(work, database, fitted):
    # One network (libtorch) beside the nearest neighbour: the rendered
    # letters still found, and the same answers from the file read back. So
    # weak a network (120 samples) is scored at the temperature of networks
    # on photos alone (0.5), not the default's 2.
    with pytest.raises(sleight.OptionError, match="temperature"):
        sleight.train(database, work / "bad.bin", networks=1, net_temperature=0)
    assert not os.path.exists(work / "bad.bin")
    model = sleight.train(database, work / "net-model.bin", networks=1, net_seed=2,
                          net_epochs=4, net_temperature=0.5)
    right = 0
    for letter in LETTERS:
        photo = sleight.render(letter=letter, profile=fitted["profile"], width=200, height=200,
                               background=(0.5, 0.5, 0.5), outputs=["color"])["color"]
        match = model.classify(photo)
        right += match["found"] and match["letter"] == letter
    assert right >= len(LETTERS) - 1, right
    assert sleight.Model(model.path).classify(photo) == match


def test_track_mirrored_matches(left_track, work):
    # mirror (track --mirror): each region matched mirrored too, a mirrored
    # match showing the other side of the hand; on by default without refine.
    as_is = sleight.track(shared_file(VIDEO), work / "left-profile", work / "left-model.bin", faces=False, mirror=False)
    assert as_is["provenance"]["options"]["mirror"] is False
    assert as_is["provenance"]["options"]["background_spread"] == 0
    assert left_track["provenance"]["options"]["mirror"] is True
    backs = [sum(f["facing"] == "back" for f in t["frames"]) for t in (as_is, left_track)]
    assert backs[1] > backs[0], backs
