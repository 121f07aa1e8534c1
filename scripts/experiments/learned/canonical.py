"""Reads what export_canonical wrote: (rows, masks, greys, features)."""
import numpy as np

SIDE = 65


def load(prefix):
    rows = [line.split() for line in open(prefix + '.txt')]
    n = len(rows)
    masks = np.fromfile(prefix + '.mask', np.uint8).reshape(n, SIDE, SIDE)
    greys = np.fromfile(prefix + '.grey', np.uint8).reshape(n, SIDE, SIDE)
    features = np.fromfile(prefix + '.feat', np.float32).reshape(n, -1)
    return rows, masks, greys, features


def letter(row):
    """A database entry's letter ('a~hand1', an alternate, is 'a')."""
    return row[0].split('~')[0]


def person_photos(rows, person, letters):
    """Of the photos' rows, the person's photos of the database's letters:
    (indices, labels)."""
    picked = [i for i, r in enumerate(rows) if r[1] == person and letter(r) in letters]
    return np.array(picked), [letter(rows[i]) for i in picked]
