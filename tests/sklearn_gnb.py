#!/usr/bin/env python3
"""scikit-learn's GaussianNB on fapbayes FAP tables, for the agreement tests.

usage: sklearn_gnb.py TRAIN.csv TEST.csv OUT.json [FOLDS.csv]

Reads FAP tables (id,subject,emotion,intensity,gender,f...); fits GaussianNB
(default var_smoothing=1e-9, priors from the class frequencies) on TRAIN and
writes its classes, theta_, var_, and for TEST the predictions and
log-posteriors. With FOLDS.csv (id,subject,fold), TRAIN is ignored: for each
fold, fits on the rows of TEST in the other folds and predicts that fold.
"""
import csv
import json
import sys

import numpy as np
from sklearn.naive_bayes import GaussianNB


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    columns = [c for c in rows[0] if c.startswith("f")]
    x = np.array([[float(r[c]) for c in columns] for r in rows])
    y = np.array([r["emotion"] for r in rows])
    ids = [r["id"] for r in rows]
    return ids, x, y


def main():
    train, test, out = sys.argv[1:4]
    ids, xt, yt = read(test)
    result = {}
    if len(sys.argv) > 4:
        with open(sys.argv[4], newline="") as f:
            fold_of = {r["id"]: int(r["fold"]) for r in csv.DictReader(f)}
        folds = np.array([fold_of[i] for i in ids])
        predictions = [None] * len(ids)
        for k in sorted(set(folds)):
            model = GaussianNB().fit(xt[folds != k], yt[folds != k])
            for i, p in zip(np.where(folds == k)[0], model.predict(xt[folds == k])):
                predictions[i] = p
        result["ids"] = ids
        result["predicted"] = predictions
    else:
        _, x, y = read(train)
        model = GaussianNB().fit(x, y)
        result = {
            "classes": list(model.classes_),
            "theta": model.theta_.tolist(),
            "var": model.var_.tolist(),
            "predicted": list(model.predict(xt)),
            "log_proba": model.predict_log_proba(xt).tolist(),
        }
    with open(out, "w") as f:
        json.dump(result, f)


if __name__ == "__main__":
    main()
