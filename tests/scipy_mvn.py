#!/usr/bin/env python3
"""An independent shared-covariance Gaussian model, for the agreement tests.

usage: scipy_mvn.py IN.json OUT.json

IN: {"train": [[...], ...], "labels": [class index per row], "test": [[...]]}
(null = unavailable value). Per class the mean of its training rows; the
pooled within-class covariance sum (x - m_c)(x - m_c)^T / (N - C); its
correlation matrix R shrunk with scikit-learn's OAS the way
../shared/reference/ckplus-2/README.md defines it (a data matrix Z of
n = N - C rows whose Z^T Z / n = R, assume_centered=True), rescaled by the
standard deviations. OUT: {"shrinkage", "covariance", "logpdf": per test row
and class, scipy.stats.multivariate_normal.logpdf of the available values
(the sub-vector and the sub-matrix)}.
"""
import json
import sys

import numpy as np
from scipy.stats import multivariate_normal
from sklearn.covariance import oas


def main():
    with open(sys.argv[1]) as f:
        data = json.load(f)
    x = np.array(data["train"], dtype=float)
    y = np.array(data["labels"])
    classes = sorted(set(y.tolist()))
    means = {c: x[y == c].mean(axis=0) for c in classes}
    scatter = sum((x[y == c] - means[c]).T @ (x[y == c] - means[c]) for c in classes)
    n = len(x) - len(classes)
    cov = scatter / n
    d = np.sqrt(np.diag(cov))
    r = cov / np.outer(d, d)
    p = r.shape[0]
    z = np.zeros((n, p))
    z[:p] = np.sqrt(n) * np.linalg.cholesky(r).T
    shrunk_r, rho = oas(z, assume_centered=True)
    shrunk = shrunk_r * np.outer(d, d)
    out = []
    for row in data["test"]:
        v = np.array([np.nan if t is None else t for t in row], dtype=float)
        o = ~np.isnan(v)
        out.append([float(multivariate_normal(means[c][o], shrunk[np.ix_(o, o)]).logpdf(v[o])) for c in classes])
    with open(sys.argv[2], "w") as f:
        json.dump({"shrinkage": float(rho), "covariance": shrunk.tolist(), "logpdf": out}, f)


if __name__ == "__main__":
    main()
