"""Learned classifiers on Sleight's default feature (issue #13, item 6).

Trains on one person's rendered database (export_canonical db) and tests on
that person's photos (export_canonical photos): 1-NN after a 128-D PCA (what
`sleight train` does), LDA as a classifier and as a 23-D metric, logistic
regression and an RBF SVM, on the same PCA.

  python3 features.py DB_PREFIX PHOTOS_PREFIX PERSON
"""
import sys

import numpy as np
from sklearn.decomposition import PCA
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
from sklearn.linear_model import LogisticRegression
from sklearn.neighbors import KNeighborsClassifier
from sklearn.svm import SVC

from canonical import letter, load, person_photos


def main(db, photos, person):
    rows, _, _, x = load(db)
    y = np.array([letter(r) for r in rows])
    photo_rows, _, _, photo_features = load(photos)
    picked, labels = person_photos(photo_rows, person, set(y))
    xt, yt = photo_features[picked], np.array(labels)
    pca = PCA(128, random_state=0).fit(x)
    z, zt = pca.transform(x), pca.transform(xt)

    def report(name, predicted):
        print(f'{person} {name}: {np.mean(predicted == yt):.3f}', flush=True)

    report('1-NN, PCA 128', KNeighborsClassifier(1).fit(z, y).predict(zt))
    for shrinkage in [0.1, 0.5, 0.9]:
        lda = LinearDiscriminantAnalysis(solver='eigen', shrinkage=shrinkage).fit(z, y)
        report(f'LDA classifier, shrinkage {shrinkage}', lda.predict(zt))
        nn = KNeighborsClassifier(1).fit(lda.transform(z)[:, :23], y)
        report(f'1-NN in LDA 23-D, shrinkage {shrinkage}',
               nn.predict(lda.transform(zt)[:, :23]))
    for c in [0.1, 1, 10]:
        report(f'logistic regression C={c}',
               LogisticRegression(C=c, max_iter=2000).fit(z, y).predict(zt))
    for c in [1, 10]:
        report(f'RBF SVM C={c}', SVC(C=c, gamma='scale').fit(z, y).predict(zt))


if __name__ == '__main__':
    main(*sys.argv[1:4])
