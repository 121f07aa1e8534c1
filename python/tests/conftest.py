"""Shared fixtures of the Python module's tests: one fitted profile, one
small database and model for each hand, made once a session (the whole
suite runs in well under a minute).

Real data comes from ../shared/data (SLEIGHT_SHARED names ../shared): under
CI=true a test whose data is missing fails, elsewhere it is skipped."""
import os
import pathlib

import pytest

import sleight

REPO = pathlib.Path(__file__).resolve().parents[2]
# A Massey open palm (class 5), fitted in `fit/` and `tests/fit_cli_test` too.
OPEN_PALM = "massey/5/hand1_5_dif_seg_1_cropped.jpeg"
VIDEO = "videos/open-close-rotate.mp4"  # a left hand, 273 frames
# Letters a rendered photo of each is told apart from on a tiny database.
LETTERS = ["a", "5", "y"]


def shared_file(relative):
    """The path of a file under ../shared/data, or a skip (a failure under CI)."""
    root = pathlib.Path(os.environ.get("SLEIGHT_SHARED", REPO.parent / "shared"))
    path = root / "data" / relative
    if not path.exists():
        message = f"{path} is missing (the shared real data)"
        if os.environ.get("CI"):
            pytest.fail(message + " under CI")
        pytest.skip(message)
    return str(path)


@pytest.fixture(scope="session")
def work(tmp_path_factory):
    return tmp_path_factory.mktemp("sleight")


@pytest.fixture(scope="session")
def fitted(work):
    """fit_photo's summary for the real open palm (a quick fit: one stage
    budget, no restarts; `sleight fit`'s defaults take about three times as long)."""
    return sleight.fit_photo(shared_file(OPEN_PALM), work / "profile", seed=1, restarts=0, max_evaluations=3000)


@pytest.fixture(scope="session")
def database(work, fitted):
    return sleight.synth(fitted["profile"], work / "db", letters=LETTERS, views=5, per_view=8, size=64, seed=3)


@pytest.fixture(scope="session")
def model(work, database):
    return sleight.train(database, work / "model.bin")


@pytest.fixture(scope="session")
def left_track(work):
    """The real video (a left hand) tracked with a made-up left profile and a
    model of open, closed and half-closed hands."""
    video = shared_file(VIDEO)
    profile = sleight.synthetic_profile(work / "left-profile", hand="left", seed=1)
    db = sleight.synth(profile, work / "left-db", letters="5,fist,c", views=5, per_view=6, size=64, seed=3)
    model = sleight.train(db, work / "left-model.bin")
    return sleight.track(video, profile, model, faces=False, out=work / "track.json")
