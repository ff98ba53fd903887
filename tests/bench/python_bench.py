#!/usr/bin/env python3
"""Classification from Python against the C++ in-process figure and scikit-learn, in one run.

usage: PYTHONPATH=build/python /usr/bin/python3 tests/bench/python_bench.py [BUILD_DIR]

100,002 FAP rows x 33 FAPs (6 classes) drawn from models/ckplus.json by
`fapbayes synth --format fapcsv`; the same classifiers as fapcsv_bench
(trained priors; the diagonal one with maximum-likelihood variances, as
GaussianNB), best of 5 each:
- C++ in process: tests/bench/fapcsv_bench on the same table;
- Python: fapbayes.Classifier.predict / .classify and the estimator's
  predict / predict_proba on the numpy array (C order, read in place);
- scikit-learn: GaussianNB.predict (and predict_proba, for the posteriors)
  and LinearDiscriminantAnalysis.predict.
Targets (issue 15): Python within 1.5x of C++, at least 10x GaussianNB.predict.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
from sklearn.discriminant_analysis import LinearDiscriminantAnalysis
from sklearn.naive_bayes import GaussianNB

import fapbayes

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build"))


def best(n, fn):
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main():
    tmp = tempfile.mkdtemp(prefix="fapbayes_python_bench_")
    data = os.path.join(tmp, "d100k")
    subprocess.run([os.path.join(BUILD, "fapbayes"), "synth", "--model", os.path.join(ROOT, "models", "ckplus.json"), "--format", "fapcsv",
                    "--per-class", "16667", "--subjects", "500", "--out", data, "--seed", "3"], check=True, capture_output=True)
    table = data
    cpp = json.loads(subprocess.run([os.path.join(BUILD, "tests", "bench", "fapcsv_bench"), table], check=True, capture_output=True, text=True).stdout)
    t = fapbayes.extract(table)
    X, y = np.ascontiguousarray(t.values), t.emotion
    gender, intensity = t.gender[0], t.intensity[0]
    model = fapbayes.train(X, y, gender=t.gender, intensity=t.intensity)
    diag = fapbayes.Classifier(model, covariance="diagonal", priors="trained", variance="ml")
    shared = fapbayes.Classifier(model, covariance="shared", priors="trained")
    est = fapbayes.FapBayesClassifier(priors="trained").fit(X, y)
    gnb = GaussianNB().fit(X, y)
    lda = LinearDiscriminantAnalysis(solver="lsqr").fit(X, y)
    rows = [
        ("naive Bayes: labels", best(5, lambda: diag.predict(X, gender, intensity)), cpp["predict_s"]),
        ("naive Bayes: posteriors", best(5, lambda: diag.classify(X, gender, intensity)), cpp["classify_s"]),
        ("shared covariance: labels", best(5, lambda: shared.predict(X, gender, intensity)), cpp["shared_predict_s"]),
        ("shared covariance: posteriors", best(5, lambda: shared.classify(X, gender, intensity)), cpp["shared_classify_s"]),
        ("FapBayesClassifier.predict (shared)", best(5, lambda: est.predict(X)), cpp["shared_predict_s"]),
        ("FapBayesClassifier.predict_proba (shared)", best(5, lambda: est.predict_proba(X)), cpp["shared_classify_s"]),
    ]
    gnb_s = best(5, lambda: gnb.predict(X))
    gnb_proba_s = best(5, lambda: gnb.predict_proba(X))
    lda_s = best(5, lambda: lda.predict(X))
    print(f"{X.shape[0]:,} rows x {X.shape[1]} FAPs, best of 5, one run")
    print("| from Python | Python | C++ in process | Python / C++ | GaussianNB.predict / Python | LDA.predict / Python |")
    print("|---|---|---|---|---|---|")
    for name, py_s, cpp_s in rows:
        print(f"| {name} | {py_s * 1e3:.2f} ms | {cpp_s * 1e3:.2f} ms | {py_s / cpp_s:.2f}x | {gnb_s / py_s:.1f}x | {lda_s / py_s:.1f}x |")
    print(f"scikit-learn: GaussianNB.predict {gnb_s * 1e3:.1f} ms, LinearDiscriminantAnalysis(solver='lsqr').predict {lda_s * 1e3:.1f} ms")
    posterior_rows = [r for r in rows if "posteriors" in r[0] or "proba" in r[0]]
    print(f"GaussianNB.predict_proba {gnb_proba_s * 1e3:.1f} ms; against it: "
          + ", ".join(f"{name} {gnb_proba_s / py_s:.1f}x" for name, py_s, _ in posterior_rows))


if __name__ == "__main__":
    main()
