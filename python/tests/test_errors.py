"""Errors: the C++ messages as Python exceptions, checked arguments, and
nothing written by a call that fails."""
import os

import numpy as np
import pytest

import sleight


def test_the_exception_classes():
    assert issubclass(sleight.Error, RuntimeError)
    assert issubclass(sleight.FileError, sleight.Error) and issubclass(sleight.FileError, OSError)
    assert issubclass(sleight.OptionError, sleight.Error) and issubclass(sleight.OptionError, ValueError)
    assert issubclass(sleight.ResourceError, sleight.Error)


@pytest.mark.parametrize("open_it", [sleight.Profile, sleight.Database, sleight.Model])
def test_a_missing_file_names_itself(tmp_path, open_it):
    missing = str(tmp_path / "nothing-here")
    with pytest.raises(sleight.FileError) as e:
        open_it(missing)
    assert str(e.value).startswith(missing + ": ") and e.value.path == missing


def test_the_message_is_the_command_line_tools(tmp_path):
    # `sleight synth --views 0` says the same, in the keyword's name.
    with pytest.raises(sleight.OptionError, match=r"^views: must be 1\.\.1000$"):
        sleight.synth(sleight.synthetic_profile(tmp_path / "p"), tmp_path / "db", views=0)
    with pytest.raises(sleight.OptionError, match=r"^yaw_range: must be 0\.\.180$") as e:
        sleight.synth(sleight.synthetic_profile(tmp_path / "p2"), tmp_path / "db2", yaw_range=200)
    assert e.value.field == "yaw_range"
    with pytest.raises(sleight.OptionError, match=r"^method: expected tree, nearest or hnsw, got 'svm'$"):
        sleight.train(tmp_path / "db", tmp_path / "m.bin", method="svm")
    with pytest.raises(sleight.OptionError, match=r"^window: must be odd"):
        sleight.track("whatever.mp4", tmp_path / "p", tmp_path / "m.bin", window=2)
    with pytest.raises(sleight.OptionError, match=r"^configuration: expected letter or sample, got 'x'$"):
        sleight.track("whatever.mp4", tmp_path / "p", tmp_path / "m.bin", configuration="x")
    with pytest.raises(sleight.OptionError, match=r"^forearm_cut: ") as e:
        sleight.track("whatever.mp4", tmp_path / "p", tmp_path / "m.bin", forearm_cut=-1)
    assert e.value.field == "forearm_cut"
    with pytest.raises(sleight.OptionError, match=r"^background_spread: "):
        sleight.track("whatever.mp4", tmp_path / "p", tmp_path / "m.bin", background_spread=99)
    with pytest.raises(sleight.OptionError, match="pose library: no pose named 'zz'") as e:
        sleight.render(letter="zz")
    assert e.value.field is None
    with pytest.raises(sleight.OptionError, match="index_mcp_flex = 400 deg is outside its limits"):
        sleight.render({"index_mcp_flex": 400})


def test_wrong_arrays_name_the_argument_and_what_was_given(model):
    with pytest.raises(TypeError, match=r"render: texture: expected a numpy uint8 array of shape \(H, W, 3\), "
                                        r"got float32 array of shape \(8, 8, 3\)"):
        sleight.render(texture=np.zeros((8, 8, 3), np.float32))
    with pytest.raises(ValueError, match=r"render: texture: .*got uint8 array of shape \(8, 8\)"):
        sleight.render(texture=np.zeros((8, 8), np.uint8))
    with pytest.raises(TypeError, match="render: texture: .*got list"):
        sleight.render(texture=[[1, 2, 3]])
    with pytest.raises(ValueError, match="render: pose: expected 26 numbers, got 25"):
        sleight.render(np.zeros(25))
    with pytest.raises(ValueError, match="no pose parameter named 'elbow'"):
        sleight.render({"elbow": 3})
    with pytest.raises(ValueError, match="render: outputs: no output named 'normals'"):
        sleight.render(outputs=["normals"])
    with pytest.raises(ValueError, match=r"classify: image: a grey \(H, W\) array needs its hand mask"):
        model.classify(np.zeros((64, 64), np.uint8))
    with pytest.raises(ValueError, match=r"classify: mask: shape \(32, 64\) differs from the image's \(64, 64\)"):
        model.classify(np.zeros((64, 64), np.uint8), mask=np.zeros((32, 64), np.uint8))
    with pytest.raises(TypeError, match=r"classify: image \(a photo\): .*got int64 array of shape \(4, 4, 3\)"):
        model.classify(np.zeros((4, 4, 3), np.int64))
    with pytest.raises(TypeError, match=r"render: letter: expected a library entry's name \(str\), got int"):
        sleight.render(letter=3)
    with pytest.raises(TypeError, match=r"render: pose\['yaw'\]: expected a number, got str"):
        sleight.render({"yaw": "30"})
    with pytest.raises(sleight.OptionError, match="render: side: expected 'left' or 'right', got 'middle'"):
        sleight.render(side="middle")


def test_a_failed_call_writes_nothing(tmp_path, model):
    with pytest.raises(sleight.FileError, match="no-such-photo.jpg"):
        sleight.fit_photo(tmp_path / "no-such-photo.jpg", tmp_path / "profile")
    with pytest.raises(sleight.OptionError, match="letters: the pose library has no entry 'zz'"):
        sleight.synth(sleight.synthetic_profile(tmp_path / "p"), tmp_path / "db", letters=["a", "zz"])
    with pytest.raises(sleight.FileError, match="no-such-db"):
        sleight.train(tmp_path / "no-such-db", tmp_path / "model.bin")
    with pytest.raises(sleight.FileError, match="no-such-video.mp4"):
        sleight.track(tmp_path / "no-such-video.mp4", tmp_path / "p", model, out=tmp_path / "track.json")
    assert sorted(os.listdir(tmp_path)) == ["p"]


def test_a_profile_and_model_of_other_hands_are_refused(tmp_path, model):
    left = sleight.synthetic_profile(tmp_path / "left", hand="left")
    with pytest.raises(sleight.OptionError, match="trained on a right hand's database, but --profile .* is a left hand"):
        sleight.track("whatever.mp4", left, model)
