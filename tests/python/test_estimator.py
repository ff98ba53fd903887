"""FapBayesClassifier: scikit-learn's conventions, and the library's numbers."""
import pickle
import sys
import warnings

import numpy as np
import pytest
from sklearn.model_selection import GroupKFold, cross_val_score
from sklearn.naive_bayes import GaussianNB
from sklearn.utils.estimator_checks import check_estimator

import fapbayes


@pytest.mark.parametrize("covariance", ["shared", "diagonal", "rda"])
def test_check_estimator(covariance):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        check_estimator(fapbayes.FapBayesClassifier(covariance=covariance))


@pytest.fixture(scope="module")
def synthetic():
    s = fapbayes.synthesize(per_class=30, subjects=10, seed=3, noise=0.3)
    return s.faps, s.emotion, np.array(s.subject), s


def test_cross_val_score_group_kfold(synthetic):
    X, y, groups, _ = synthetic
    scores = cross_val_score(fapbayes.FapBayesClassifier(), X, y, groups=groups, cv=GroupKFold(5))
    assert scores.shape == (5,)
    # drawn from the model's own Gaussians: far above chance (1/6)
    assert scores.mean() > 0.6


def test_probabilities_are_the_library_classifier_in_classes_order(synthetic):
    X, y, _, s = synthetic
    # add neutral rows: sorted labels put "neutral" between "joy" and "sadness", unlike the library's order
    rng = np.random.default_rng(0)
    Xn = rng.normal(0, 20, size=(40, X.shape[1]))
    X2 = np.vstack([X, Xn])
    y2 = np.concatenate([y, np.array(["neutral"] * 40, dtype=object)])
    intensity = list(s.intensity) + ["none"] * 40
    est = fapbayes.FapBayesClassifier().fit(X2, y2, intensity=intensity)
    assert list(est.classes_) == ["anger", "disgust", "fear", "joy", "neutral", "sadness", "surprise"]
    proba = est.predict_proba(X2)
    lib = fapbayes.Classifier(fapbayes.train(X2, y2, intensity=intensity)).classify(X2)
    for k, c in enumerate(est.classes_):
        np.testing.assert_allclose(proba[:, k], lib.posterior[:, lib.columns.index(c)], rtol=1e-12, atol=1e-300)
    np.testing.assert_array_equal(est.predict(X2), est.classes_[np.argmax(proba, axis=1)])
    np.testing.assert_allclose(est.predict_log_proba(X2), np.log(proba), rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("covariance", ["shared", "diagonal"])
def test_synonym_labels_out_of_alphabetical_order_keep_classes_order(covariance):
    # classes_ sorts the labels (angry, disgusted, happy, scared), which are
    # anger, disgust, joy, fear: neither the library's order nor that of the
    # emotions' names. Each column must still be its class's.
    rng = np.random.default_rng(4)
    labels = np.array(["scared", "happy", "angry", "disgusted"], dtype=object)
    centres = {"scared": 0.0, "happy": 10.0, "angry": 20.0, "disgusted": 30.0}
    y = np.repeat(labels, 25)
    X = np.array([[centres[c] + rng.normal(0, 1), rng.normal(0, 1)] for c in y])
    est = fapbayes.FapBayesClassifier(covariance=covariance).fit(X, y)
    assert list(est.classes_) == ["angry", "disgusted", "happy", "scared"]
    proba = est.predict_proba(X)
    np.testing.assert_array_equal(est.classes_[np.argmax(proba, axis=1)], est.predict(X))
    # Well separated: every row's own class has the highest probability, in its column.
    np.testing.assert_array_equal(est.classes_[np.argmax(proba, axis=1)], y)


def test_diagonal_ml_is_gaussian_nb():
    rng = np.random.default_rng(5)
    X = np.vstack([rng.normal(m, s, size=(50, 4)) for m, s in ((0, 1), (1.5, 2), (-1, 0.5))])
    y = np.repeat(["a", "b", "c"], 50)
    ours = fapbayes.FapBayesClassifier(covariance="diagonal", variance="ml").fit(X, y)
    theirs = GaussianNB().fit(X, y)  # equal class counts: its priors are uniform too
    np.testing.assert_allclose(ours.predict_proba(X), theirs.predict_proba(X), rtol=1e-9, atol=1e-12)
    np.testing.assert_array_equal(ours.predict(X), theirs.predict(X))


def test_labels_of_any_kind_and_pickle():
    rng = np.random.default_rng(2)
    X = np.vstack([rng.normal(0, 1, (20, 3)), rng.normal(4, 1, (20, 3))])
    for y in (np.repeat([3, 7], 20), np.repeat(["x", "y"], 20)):
        est = fapbayes.FapBayesClassifier().fit(X, y)
        assert list(est.classes_) == sorted(set(y.tolist()))
        back = pickle.loads(pickle.dumps(est))
        np.testing.assert_array_equal(back.predict_proba(X), est.predict_proba(X))
        assert est.score(X, y) > 0.95


def test_emotion_labels_make_a_model_the_cli_can_use(synthetic, tmp_path):
    X, y, _, _ = synthetic
    est = fapbayes.FapBayesClassifier().fit(X, ["happy" if e == "joy" else e for e in y])
    assert "happy" in est.classes_ and est.model_.emotions == ["anger", "disgust", "fear", "joy", "sadness", "surprise"]
    assert est.model_.faps == list(fapbayes.FAPS)
    path = tmp_path / "m.json"
    est.model_.save(str(path))
    again = fapbayes.Classifier(fapbayes.Model.load(str(path))).classify(X)
    np.testing.assert_allclose(again.posterior, est.predict_proba(X)[:, [list(est.classes_).index(c) for c in
                                                                         ["anger", "disgust", "fear", "happy", "sadness", "surprise"]]],
                               rtol=1e-12, atol=1e-300)


def test_nan_rows_in_shared_training_are_left_out_with_a_warning():
    rng = np.random.default_rng(1)
    X = np.vstack([rng.normal(0, 1, (20, 3)), rng.normal(3, 1, (20, 3))])
    y = np.repeat([0, 1], 20)
    Xn = X.copy()
    Xn[0, 1] = np.nan
    with pytest.warns(UserWarning, match="1 training rows with NaN left out"):
        est = fapbayes.FapBayesClassifier().fit(Xn, y)
    np.testing.assert_array_equal(est.predict_proba(X), fapbayes.FapBayesClassifier().fit(X[1:], y[1:]).predict_proba(X))


def test_get_set_params():
    est = fapbayes.FapBayesClassifier(covariance="diagonal", var_smoothing=1e-6)
    assert est.get_params() == {"covariance": "diagonal", "priors": "uniform", "var_smoothing": 1e-6, "variance": "sample", "faps": None, "rda_alpha": 0.5}
    est.set_params(covariance="shared")
    assert est.covariance == "shared"
    assert "Gaussian Bayes classifier of emotions" in fapbayes.FapBayesClassifier.__doc__


def test_predicted_labels_keep_their_type_and_references():
    rng = np.random.default_rng(8)
    X = np.vstack([rng.normal(0, 1, (30, 3)), rng.normal(3, 1, (30, 3)), rng.normal(-3, 1, (30, 3))])
    for y in (np.repeat([3, 7, 11], 30), np.repeat(["x", "yy", "z"], 30), np.repeat(np.array(["".join(["label ", str(k)]) for k in range(3)], dtype=object), 30)):  # made at run time: not interned
        est = fapbayes.FapBayesClassifier().fit(X, y)
        out = est.predict(X)
        assert out.dtype == est.classes_.dtype and out.shape == (90,)
        # the labels of the most probable classes, computed here with numpy from the probabilities
        np.testing.assert_array_equal(out, est.classes_[np.argmax(est.predict_proba(X), axis=1)])
        assert (out == y).mean() > 0.9
    # an object label is referenced once per row that carries it, and released with the result
    del out
    label = est.classes_[1]
    before = sys.getrefcount(label)
    out = est.predict(np.asfortranarray(X))
    uses = sum(o is label for o in out)
    assert uses > 20 and sys.getrefcount(label) == before + uses
    del out
    assert sys.getrefcount(label) == before


def test_classifier_predict_names_equal_classify_in_both_memory_orders():
    model = fapbayes.load_model(reference="mean-neutral")  # seven classes, neutral among them
    emotions = ["anger", "disgust", "fear", "joy", "sadness", "surprise"]
    X = np.vstack([fapbayes.sample_faps(model, e, 70, seed=4 + k) for k, e in enumerate(emotions)]
                  + [fapbayes.sample_faps(model, "neutral", 70, intensity="none", seed=11)])
    X = np.ascontiguousarray(X[np.random.default_rng(1).permutation(len(X))])
    c = fapbayes.Classifier(model)
    assert len(c.classes) == 7
    names = c.classify(X).emotion
    assert len(set(names)) == 7
    for M in (X, np.asfortranarray(X)):
        out = c.predict(M)
        assert out.dtype == object
        np.testing.assert_array_equal(out, names)
