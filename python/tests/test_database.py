"""sleight.Database and sleight.synth: a database as named arrays."""
import json
import os

import numpy as np

import sleight
from conftest import LETTERS


def test_synth_makes_every_letter_view_and_perturbation(database):
    assert len(database) == len(LETTERS) * 5 * 8
    assert database.labels == LETTERS
    assert [yaw for yaw, _ in database.views] == [-40, -20, 0, 20, 40]
    assert (database.width, database.height) == (64, 64)
    assert os.path.exists(os.path.join(database.path, "manifest.json"))


def test_values_are_named_as_in_the_manifest(database):
    with open(os.path.join(database.path, "manifest.json")) as f:
        manifest = json.load(f)
    assert database.value_names == manifest["values"] == sleight.value_names()
    assert database.manifest["samples"] == manifest["samples"] == len(database)
    values = database.values
    assert values.shape == (len(database), 52) and values.dtype == np.float64
    assert database.label.dtype == np.int32 and database.view.dtype == np.int32
    assert database.seed.dtype == np.uint64 and len(set(database.seed.tolist())) == len(database)
    column = {name: values[:, i] for i, name in enumerate(database.value_names)}
    # Each sample's view angles are its view's, and its letter is one of the labels.
    views = np.array(database.views)
    assert np.allclose(column["view_yaw_deg"], views[database.view, 0])
    assert np.allclose(column["view_pitch_deg"], views[database.view, 1])
    assert set(database.label.tolist()) == set(range(len(LETTERS)))
    params = database.params(17)
    assert list(params) == database.value_names
    assert np.allclose([params[n] for n in database.value_names], values[17])
    assert database.params(-1) == database.params(len(database) - 1)


def test_images_masks_and_samples(database):
    images, masks = database.images(), database.masks()
    assert images.shape == masks.shape == (len(database), 64, 64) and images.dtype == np.uint8
    assert set(np.unique(masks)) == {0, 255}
    assert (masks.reshape(len(database), -1) > 0).sum(axis=1).min() > 50  # a hand in every sample
    sample = database[9]
    assert (sample["image"] == images[9]).all() and (sample["mask"] == masks[9]).all()
    assert sample["letter"] == database.labels[database.label[9]]
    chunk = database.chunk(0)
    assert database.num_chunks == 1
    assert (chunk["images"] == images).all() and (chunk["values"] == database.values).all()
    assert (chunk["index"] == np.arange(len(database))).all()


def test_reopened_database_reads_the_same(database):
    again = sleight.Database(database.path)
    assert (again.values == database.values).all() and again.labels == database.labels


def test_export_dataset_as_webdataset(database, tmp_path):
    import tarfile
    out = tmp_path / "wds"
    summary = sleight.export_dataset(database, out, format="wds", depth=True)
    assert summary["samples"] == len(database) and summary["parts_kept"] == 0
    with open(out / "dataset.json") as f:
        dataset = json.load(f)
    assert dataset["values"] == database.value_names and dataset["images"] == ["grey", "mask", "depth"]
    names = []
    for part in dataset["parts"]:
        with tarfile.open(out / (part["name"] + ".tar")) as tar:
            names += tar.getnames()
    assert len([n for n in names if n.endswith(".json")]) == len(database)
    record_name = sorted(n for n in names if n.endswith(".json"))[5]
    with tarfile.open(out / (dataset["parts"][0]["name"] + ".tar")) as tar:
        record = json.load(tar.extractfile(record_name))
    assert np.allclose([record["params"][n] for n in database.value_names], database.values[5])
    try:
        sleight.export_dataset(database, out)
        assert False, "an existing folder must be refused"
    except sleight.FileError as e:
        assert "exists; the export writes a new folder" in str(e)


def test_synth_renders_the_builtin_letter_forms_unless_told(tmp_path):
    profile = sleight.synthetic_profile(tmp_path / "p")
    with_forms = sleight.synth(profile, tmp_path / "db", letters="a,5", views=1, per_view=2, size=32)
    alone = sleight.synth(profile, tmp_path / "db2", letters="a,5", views=1, per_view=2, size=32,
                          builtin_forms=False)
    # A letter's forms share its samples: the same size either way.
    assert len(with_forms) == len(alone) == 2 * 2
    assert "a~handy" in json.dumps(with_forms.manifest)
    assert "a~handy" not in json.dumps(alone.manifest)
