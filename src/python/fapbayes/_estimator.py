"""FapBayesClassifier: the library's Gaussian Bayes classifier as a scikit-learn estimator."""
from __future__ import annotations

import warnings

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted

from . import EMOTIONS, FAPS, Classifier, _native, train

_MAX_CLASSES = len(EMOTIONS)
# Columns of generic features (not FAPs): numbered as FAPs 3, 4, ... (the low-level FAPs; 66 at most).
_FIRST_GENERIC_FAP, _LAST_FAP = 3, 68


class FapBayesClassifier(ClassifierMixin, BaseEstimator):
    """Gaussian Bayes classifier of emotions over FAPs (fapbayes' model and classifier).

    Fitting trains a fapbayes model on X (n_samples, n_features): a mean per
    class (and, given, per gender and intensity) and per FAP, and either one
    covariance shared by the classes, pooled over the cells and OAS-shrunk
    (``covariance="shared"``, linear discriminants as LDA) or a variance per
    class and FAP (``covariance="diagonal"``, naive Bayes as GaussianNB).
    Prediction is the library's classifier: exactly the numbers that
    ``fapbayes classify`` gives with the same model.

    Parameters
    ----------
    covariance : {"shared", "diagonal", "rda"}, default="shared"
        "rda": a covariance per emotion blended with the shared one
        (regularised discriminant analysis), weighted by rda_alpha.
    rda_alpha : float, default=0.5
        With "rda": the shared covariance's weight in each blend, in (0, 1]
        (1: the shared model); the command line's --rda-alpha.
    priors : {"uniform", "trained"}, default="uniform"
        Class priors: equal, or the training counts.
    var_smoothing : float, default=1e-9
        Every variance gets var_smoothing times the largest per-feature
        variance (the variance floor, as GaussianNB's).
    variance : {"sample", "ml"}, default="sample"
        Cells' variances with n - 1 (sample) or n (maximum likelihood, GaussianNB's).
    faps : list of int or None, default=None
        The FAP numbers of X's columns. None: ``fapbayes.FAPS`` when X has 33
        columns, else generic features (at most 66).

    Labels: y may be any labels (at most 7 classes). When every label is an
    emotion name or synonym ("joy", "happy", "neutral", ...), the classes
    are those emotions and ``model_`` is a model the command line can use;
    other labels are mapped to the classifier's class slots in sorted order.

    ``fit``, ``predict``, ``predict_proba`` and ``predict_log_proba`` also
    take ``gender`` and ``intensity``: None, one label for every row, or one
    per row ("female"/"male"/"unknown"; "mild"/"strong"). Without them every
    training row is one intensity (stored as "strong") and of unknown
    gender. NaN in X is a FAP that the sample lacks: it is marginalised
    out exactly (a sample with NaN cannot train the shared covariance:
    use "diagonal" then).

    Attributes
    ----------
    classes_ : ndarray of shape (n_classes,)
    n_features_in_ : int
    model_ : fapbayes.Model, the trained model
    classifier_ : fapbayes.Classifier
    emotions_ : list of str, the emotion slot of each class
    """

    def __init__(self, covariance="shared", priors="uniform", var_smoothing=1e-9, variance="sample", faps=None, rda_alpha=0.5):
        self.covariance = covariance
        self.rda_alpha = rda_alpha
        self.priors = priors
        self.var_smoothing = var_smoothing
        self.variance = variance
        self.faps = faps

    def _more_tags(self):
        return {"allow_nan": True}

    def _columns(self, n_features):
        if self.faps is not None:
            faps = [int(f) for f in self.faps]
            if len(faps) != n_features:
                raise ValueError(f"faps names {len(faps)} FAPs for {n_features} columns of X")
            return faps
        if n_features == len(FAPS):
            return list(FAPS)
        if n_features > _LAST_FAP - _FIRST_GENERIC_FAP + 1:
            raise ValueError(f"FapBayesClassifier takes at most {_LAST_FAP - _FIRST_GENERIC_FAP + 1} features (FAPs), X has {n_features}")
        return list(range(_FIRST_GENERIC_FAP, _FIRST_GENERIC_FAP + n_features))

    def fit(self, X, y, gender=None, intensity=None):
        """Train on X (n_samples, n_features) with labels y; returns self."""
        X, y = self._validate_data(X, y, dtype=np.float64, force_all_finite="allow-nan")
        check_classification_targets(y)
        self.classes_, index = np.unique(y, return_inverse=True)
        if len(self.classes_) > _MAX_CLASSES:
            raise ValueError(f"FapBayesClassifier has at most {_MAX_CLASSES} classes (the six emotions and neutral); y has {len(self.classes_)}")
        counts = np.bincount(index, minlength=len(self.classes_))
        if counts.max() < 2:
            raise ValueError(f"FapBayesClassifier needs 2 samples of a class at least (a mean and a spread), found n_samples = {X.shape[0]} "
                             f"and {counts.max()} sample per class")
        for c, n in zip(self.classes_, counts):
            if n < 2:
                warnings.warn(f"class {c!r} has 1 sample: too few for a spread, so it is never predicted (probability 0)", UserWarning)
        names = [_native.parse_emotion(c) if isinstance(c, str) else None for c in self.classes_]
        if all(names) and len(set(names)) == len(names):
            self.emotions_ = list(names)
        else:
            self.emotions_ = list(EMOTIONS[: len(self.classes_)])
        emotion_of_row = np.array(self.emotions_, dtype=object)[index]
        if intensity is None:
            intensity = "strong"
        if self.covariance not in ("shared", "diagonal", "rda"):
            raise ValueError(f"covariance: expected 'shared', 'diagonal' or 'rda', found {self.covariance!r}")
        # Rows with NaN: the library's one policy (fapbayes.train; the command line's train).
        self.model_ = train(X, list(emotion_of_row), gender=gender, intensity=intensity, faps=self._columns(X.shape[1]),
                            scatter=self.covariance != "diagonal")
        self.classifier_ = Classifier(self.model_, covariance=self.covariance, priors=self.priors, var_smoothing=self.var_smoothing,
                                      variance=self.variance, rda_alpha=self.rda_alpha)
        # Emotion code (library order) -> index into classes_.
        self._class_of_code = np.full(_MAX_CLASSES + 1, -1, dtype=np.intp)
        for k, e in enumerate(self.emotions_):
            self._class_of_code[EMOTIONS.index(e)] = k
        # Emotion code -> label, in one look-up per row (codes of classes the model lacks never come back).
        self._label_of_code = self.classes_[np.maximum(self._class_of_code, 0)]
        return self

    def _check_X(self, X):
        check_is_fitted(self)
        # A float64 matrix goes to the library as it is (read in place, any
        # memory order; the library rejects infinite values itself).
        if isinstance(X, np.ndarray) and X.dtype == np.float64 and X.ndim == 2:
            self._check_n_features(X, reset=False)
            return X
        return self._validate_data(X, dtype=np.float64, force_all_finite="allow-nan", reset=False)

    def predict(self, X, gender=None, intensity=None):
        """The most probable class of each row of X."""
        X = self._check_X(X)
        return self.classifier_._native.predict(X, gender, intensity, self._label_of_code)

    def predict_log_proba(self, X, gender=None, intensity=None):
        """log p(class | x), columns in classes_ order."""
        return self._classify(X, gender, intensity)["log_posterior"]

    def predict_proba(self, X, gender=None, intensity=None):
        """p(class | x), columns in classes_ order."""
        return self._classify(X, gender, intensity)["posterior"]

    def _classify(self, X, gender, intensity):
        X = self._check_X(X)
        r = self.classifier_._native.classify(X, gender, intensity, self.emotions_)
        if r["errors"]:
            row, message = r["errors"][0]
            raise ValueError(f"{len(r['errors'])} rows could not be classified; row {row}: {message}")
        return r
