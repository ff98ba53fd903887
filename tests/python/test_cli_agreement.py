"""The module gives the command line's numbers on the same inputs: FAPs,
models, predictions and posteriors (posteriors to 1e-12 relative)."""
import csv

import numpy as np
import pytest

import fapbayes


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def posteriors(rows, columns):
    return np.array([[float(r["p_" + c]) for c in columns] for r in rows])


def test_faps_equal_cli_extract(cli, manifest, tmp_path):
    names = fapbayes.fap_names()
    d = fapbayes.read_dataset(manifest)
    X = fapbayes.measure_faps(d.expressive, d.neutral)
    # --precision 0: every digit of the double; the default: 9 significant digits (half a unit of the 9th: 5e-9 relative).
    for precision, rtol in (("0", 1e-15), ("9", 5e-9)):
        out = tmp_path / f"faps{precision}.csv"
        cli("extract", manifest, "-o", out, "--precision", precision)
        rows = read_csv(out)
        expected = np.array([[float(r[n]) if r[n] else np.nan for n in names] for r in rows])
        assert [r["id"] for r in rows] == d.id
        assert X.shape == (len(rows), 33)
        np.testing.assert_allclose(X, expected, rtol=rtol, atol=0)
        if precision == "9":
            digits = [len(r[n].lstrip("-").replace(".", "").lstrip("0")) for r in rows for n in names if r[n] and "e" not in r[n]]
            assert max(digits) == 9, max(digits)
    t = fapbayes.extract(manifest)
    np.testing.assert_array_equal(t.values, X)
    assert list(t.to_pandas().columns) == list(rows[0].keys())


@pytest.mark.parametrize("covariance", ["shared", "diagonal"])
def test_posteriors_equal_cli_classify(cli, manifest, tmp_path, covariance):
    out = tmp_path / "p.csv"
    model = fapbayes._default_model_path()
    cli("classify", manifest, "--model", model, "--covariance", covariance, "--precision", "0", "-o", out)
    rows = read_csv(out)
    d = fapbayes.read_dataset(manifest)
    X = fapbayes.measure_faps(d.expressive, d.neutral)
    c = fapbayes.Classifier(model, covariance=covariance)
    p = c.classify(X, gender=d.gender, intensity=d.intensity, ids=d.id, true=d.emotion)
    assert p.columns == ["anger", "disgust", "fear", "joy", "sadness", "surprise"]
    np.testing.assert_allclose(p.posterior, posteriors(rows, p.columns), rtol=1e-12, atol=1e-300)
    assert list(p.emotion) == [r["predicted"] for r in rows]
    assert list(p.intensity) == [r["intensity"] for r in rows]
    frame = p.to_pandas()
    assert list(frame.columns) == [k for k in rows[0].keys() if k != "p_neutral"]
    assert list(frame["id"]) == [r["id"] for r in rows]
    # predict (labels only, the batch kernel) agrees with the posteriors
    assert list(c.predict(X, gender=d.gender, intensity=d.intensity)) == list(p.emotion)


@pytest.mark.parametrize("alpha", [0.25, 0.75])
def test_rda_blend_equals_cli_rda_alpha(cli, manifest, tmp_path, alpha):
    out = tmp_path / "p.csv"
    model = fapbayes._default_model_path()
    cli("classify", manifest, "--model", model, "--covariance", "rda", "--rda-alpha", alpha, "--precision", "0", "-o", out)
    rows = read_csv(out)
    d = fapbayes.read_dataset(manifest)
    X = fapbayes.measure_faps(d.expressive, d.neutral)
    c = fapbayes.Classifier(model, covariance="rda", rda_alpha=alpha)
    assert c.rda_alpha == alpha
    p = c.classify(X, gender=d.gender, intensity=d.intensity)
    np.testing.assert_allclose(p.posterior, posteriors(rows, p.columns), rtol=1e-12, atol=1e-300)
    # another blend gives other posteriors (the weight is used, not only stored)
    other = fapbayes.Classifier(model, covariance="rda", rda_alpha=0.5).classify(X, gender=d.gender, intensity=d.intensity)
    assert np.abs(other.posterior - p.posterior).max() > 1e-3
    # the estimator passes it on, pickling keeps it
    est = fapbayes.FapBayesClassifier(covariance="rda", rda_alpha=alpha)
    assert est.get_params()["rda_alpha"] == alpha
    import pickle
    assert pickle.loads(pickle.dumps(c)).rda_alpha == alpha
    with pytest.raises(ValueError, match=r"rda_alpha: expected a weight in \(0, 1\]"):
        fapbayes.Classifier(model, covariance="rda", rda_alpha=0)


def test_generated_data_agrees_with_cli(cli, tmp_path):
    out_dir = tmp_path / "synth"
    cli("synth", "--per-class", 5, "--subjects", 4, "--seed", 11, "--noise", 0.5, "--pose", "-o", out_dir)
    manifest = out_dir / "synthetic-manifest.csv"
    out = tmp_path / "p.csv"
    cli("classify", manifest, "--model", fapbayes._default_model_path(), "--precision", "0", "-o", out)
    rows = read_csv(out)
    d = fapbayes.read_dataset(manifest)
    assert len(d) == 30 == len(rows)
    p = fapbayes.Classifier().classify(fapbayes.measure_faps(d.expressive, d.neutral), gender=d.gender, intensity=d.intensity)
    np.testing.assert_allclose(p.posterior, posteriors(rows, p.columns), rtol=1e-12, atol=1e-300)
    # the same draw in process: the same FAPs as the landmarks the CLI wrote give back
    s = fapbayes.synthesize(per_class=5, subjects=4, seed=11, noise=0.5, pose=True)
    assert s.id == d.id and list(s.emotion) == list(d.emotion)


def test_trained_model_equals_cli_train(cli, manifest, tmp_path):
    out = tmp_path / "m.json"
    cli("train", manifest, "-o", out)
    expected = fapbayes.Model.load(str(out))
    t = fapbayes.extract(manifest)
    got = fapbayes.train(t.values, t.emotion, gender=t.gender, intensity=t.intensity)
    a, b = expected.cells(), got.cells()
    assert a["keys"] == b["keys"]
    for k in ("n", "mean", "m2"):
        np.testing.assert_allclose(b[k], a[k], rtol=1e-12)
    for key in a["keys"]:
        np.testing.assert_allclose(got.scatter(*key), expected.scatter(*key), rtol=1e-9, atol=1e-9)


def test_photographs_agree_with_cli(cli, source, tmp_path):
    photo = source / "data" / "photos" / "2008_002506.jpg"
    out = tmp_path / "p.csv"
    cli("classify", "--images", photo, "--precision", "0", "-o", out)
    rows = read_csv(out)
    p = fapbayes.classify_image(fapbayes.read_image(photo), name=str(photo))
    assert len(p) == len(rows) >= 1
    np.testing.assert_allclose(p.posterior, posteriors(rows, p.columns), rtol=1e-12, atol=1e-300)
    assert list(p.emotion) == [r["predicted"] for r in rows]


@pytest.mark.parametrize("neutral", ["auto", "first:3", "mean"])
def test_timeline_equals_cli_timeline(cli, tmp_path, neutral):
    seq = tmp_path / "seq.csv"
    cli("animate", "neutral@0", "joy:strong@0.8", "neutral@1.6", "fear:mild@2.4", "neutral@3.2", "--landmarks", seq, "--seed", 4)
    out, events = tmp_path / "t.csv", tmp_path / "e.csv"
    cli("timeline", seq, "--neutral", neutral, "--events", events, "-o", out)
    rows = read_csv(out)
    marks = fapbayes.read_landmarks(seq)
    times = np.array([float(r["time"]) for r in rows])
    t = fapbayes.timeline(marks, times=times, neutral=neutral, source=str(seq))
    assert len(t) == len(rows) == 81
    np.testing.assert_allclose(t.posterior, posteriors(rows, t.columns), rtol=1e-12, atol=1e-300)
    assert list(t.emotion) == [r["emotion"] for r in rows]
    expected = [(e["emotion"], int(e["apex_frame"])) for e in read_csv(events)]
    assert [(e["emotion"], e["apex_frame"]) for e in t.events] == expected
    assert [e for e, _ in expected] == ["joy", "fear"]
    assert list(t.to_pandas().columns) == list(rows[0].keys())


def test_stream_timeline_equals_cli_and_marks_its_neutral_frames(cli, tmp_path):
    seq = tmp_path / "seq.csv"
    cli("animate", "neutral@0", "joy:strong@0.8", "neutral@1.6", "--landmarks", seq, "--seed", 6)
    out = tmp_path / "t.csv"
    cli("timeline", seq, "--lag", "2", "-o", out)
    rows = read_csv(out)
    marks = fapbayes.read_landmarks(seq)
    t = fapbayes.timeline(marks, times=np.array([float(r["time"]) for r in rows]), lag=2, source=str(seq))
    np.testing.assert_allclose(t.posterior, posteriors(rows, t.columns), rtol=1e-12, atol=1e-300)
    assert list(t.neutral_n) == [int(r["neutral_n"]) for r in rows]
    assert list(t.neutral_used.astype(int)) == [int(r["neutral_used"]) for r in rows]
    assert [int(r["frame"]) for r in rows if r["neutral_used"] == "1"] == t.neutral_frames
    assert int(rows[0]["neutral_n"]) == 1  # the first frame has only itself
