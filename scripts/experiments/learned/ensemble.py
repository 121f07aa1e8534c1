"""The CNN's photos' log-probabilities (cnn.py --save, one file per training
seed) averaged, alone and with the product's nearest neighbour: each
letter's score is the mean log-probability less the photo's squared
distance to the letter's nearest render (128-D PCA), divided by T times the
median nearest distance.

  python3 ensemble.py DB_PREFIX PHOTOS_PREFIX PERSON SAVED.npy [SAVED.npy ...]
"""
import sys

import numpy as np
from sklearn.decomposition import PCA

from canonical import letter, load, person_photos


def main(db, photos, person, saved):
    rows, _, _, x = load(db)
    names = [letter(r) for r in rows]
    classes = sorted(set(names))
    index = {c: i for i, c in enumerate(classes)}
    y = np.array([index[n] for n in names])
    photo_rows, _, _, photo_features = load(photos)
    picked, labels = person_photos(photo_rows, person, set(classes))
    yt = np.array([index[n] for n in labels])
    pca = PCA(128, random_state=0).fit(x)
    z, zt = pca.transform(x), pca.transform(photo_features[picked])
    d2 = (zt ** 2).sum(1)[:, None] + (z ** 2).sum(1)[None] - 2 * zt @ z.T
    nearest = np.stack([d2[:, y == c].min(1) for c in range(len(classes))], 1)
    print(f'{person} 1-NN: {np.mean(nearest.argmin(1) == yt):.3f}')
    each = [np.load(f) for f in saved]
    for f, lp in zip(saved, each):
        print(f'{person} CNN {f}: {np.mean(lp.argmax(1) == yt):.3f}')
    mean = np.mean(each, 0)
    print(f'{person} CNN, mean of {len(each)}: {np.mean(mean.argmax(1) == yt):.3f}')
    scale = np.median(nearest.min(1))
    for t in [0.25, 0.5, 1, 2, 4]:
        score = mean - nearest / (t * scale)
        print(f'{person} CNN mean and 1-NN, T={t}: {np.mean(score.argmax(1) == yt):.3f}')


if __name__ == '__main__':
    main(sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:])
