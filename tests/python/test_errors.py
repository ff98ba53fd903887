"""Bad input from Python: a clear exception with the command line's message, never a crash."""
import numpy as np
import pytest

import fapbayes


def pts_text(points, bad_line=None):
    lines = ["version: 1", "n_points: 68", "{"] + [f"{x} {y}" for x, y in points] + ["}"]
    if bad_line is not None:
        lines[bad_line - 1] = "12.5 twelve"
    return "\n".join(lines) + "\n"


def test_wrong_shapes():
    c = fapbayes.Classifier()
    with pytest.raises(ValueError, match=r"expected 33 columns \(one per model FAP\), found 5"):
        c.classify(np.zeros((3, 5)))
    with pytest.raises(ValueError, match=r"expected a 2-D array"):
        c.predict(np.zeros(33))
    with pytest.raises(ValueError, match=r"shape \(68, 2\) or \(n, 68, 2\).*found shape \(67, 2\)"):
        fapbayes.measure_faps(np.zeros((67, 2)))
    with pytest.raises(ValueError, match=r"neutral: 1 faces for 2 expressive faces"):
        fapbayes.measure_faps(np.zeros((2, 68, 2)), np.zeros((68, 2)))


def test_non_finite_values():
    c = fapbayes.Classifier()
    X = np.zeros((2, 33))
    X[1, 3] = np.inf
    with pytest.raises(fapbayes.InputError, match=r"f6_stretch_l_cornerlip is \+inf"):
        c.predict(X)
    faces = np.zeros((68, 2))
    faces[10, 1] = np.nan
    with pytest.raises(ValueError, match=r"point 10 has y = nan"):
        fapbayes.measure_faps(faces)


def test_nan_is_marginalised_as_the_cli_does(cli, manifest, tmp_path):
    t = fapbayes.extract(manifest)
    frame = t.to_pandas()
    frame.loc[0, "f3_open_jaw"] = np.nan
    frame.loc[1, t.columns[5:15]] = np.nan
    table = tmp_path / "faps.csv"
    frame.to_csv(table, index=False, na_rep="")
    out = tmp_path / "p.csv"
    cli("classify", table, "--model", fapbayes._default_model_path(), "--precision", "0", "-o", out)
    import csv
    rows = list(csv.DictReader(open(out)))
    X = frame[t.columns].to_numpy()
    p = fapbayes.Classifier().classify(X, gender=t.gender, intensity=t.intensity)
    expected = np.array([[float(r["p_" + c]) for c in p.columns] for r in rows])
    np.testing.assert_allclose(p.posterior, expected, rtol=1e-12, atol=1e-300)
    # and a marginal is not the zero-filled row
    filled = fapbayes.Classifier().classify(np.nan_to_num(X[:2]), gender=t.gender[:2], intensity=t.intensity[:2])
    assert not np.allclose(filled.posterior[1], p.posterior[1])


def test_missing_and_bad_files(tmp_path):
    with pytest.raises(fapbayes.InputError, match="nothing-here.pts"):
        fapbayes.read_landmarks(tmp_path / "nothing-here.pts")
    bad = tmp_path / "bad.pts"
    bad.write_text(pts_text([(k, k) for k in range(68)], bad_line=9))
    with pytest.raises(fapbayes.InputError, match=r"bad\.pts.*9"):
        fapbayes.read_landmarks(bad)
    good = fapbayes.load_model().to_json()
    corrupt = tmp_path / "corrupt.json"
    corrupt.write_text(good[: len(good) // 2])
    with pytest.raises(fapbayes.InputError, match="corrupt.json"):
        fapbayes.load_model(corrupt)
    with pytest.raises(fapbayes.InputError, match="corrupt.json"):
        fapbayes.Classifier(str(corrupt))


def test_bad_labels_and_options():
    c = fapbayes.Classifier()
    X = np.zeros((2, 33))
    with pytest.raises(ValueError, match=r"gender\[1\]: expected female, male or unknown, found 'yes'"):
        c.classify(X, gender=["female", "yes"])
    with pytest.raises(ValueError, match=r"expected one label per sample \(2\), found 3"):
        c.classify(X, intensity=["mild"] * 3)
    with pytest.raises(ValueError, match="covariance: expected shared, diagonal or rda"):
        fapbayes.Classifier(covariance="full")
    with pytest.raises(fapbayes.InputError, match="no scatter matrices"):
        fapbayes.Classifier(fapbayes.train(np.random.default_rng(0).normal(size=(20, 33)), ["joy"] * 10 + ["fear"] * 10, scatter=False),
                            covariance="shared")
    with pytest.raises(ValueError, match=r"emotion\[0\]: expected an emotion"):
        fapbayes.train(X, ["contempt", "joy"])


def test_a_bad_sample_in_a_dataset_is_named(tmp_path, source):
    lm = source / "data" / "synthetic-ckplus"
    manifest = tmp_path / "m.csv"
    lines = open(lm / "synthetic-manifest.csv").read().splitlines()
    rows = [lines[0]]
    for line in lines[1:4]:
        f = line.split(",")
        f[4], f[5] = str(lm / f[4]), str(lm / f[5])
        rows.append(",".join(f))
    f = rows[2].split(",")
    f[5] = str(tmp_path / "missing.txt")
    rows[2] = ",".join(f)
    manifest.write_text("\n".join(rows) + "\n")
    with pytest.raises(fapbayes.InputError, match=r"1 samples could not be read:\n.*missing\.txt"):
        fapbayes.read_dataset(manifest)
    with pytest.warns(UserWarning, match="missing.txt"):
        d = fapbayes.read_dataset(manifest, on_error="warn")
    assert len(d) == 2 and len(d.errors) == 1
