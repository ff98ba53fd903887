"""fapbayes: facial expressions of emotion through MPEG-4 Facial Animation Parameters.

The C++ library behind the ``fapbayes`` command line, with numpy arrays in
and out. Conventions, as the command line's:

- landmarks: pixels, image x to the right, y downwards, the 68 points of
  the iBUG/dlib scheme in their order, arrays of shape (68, 2) or (n, 68, 2);
  "left" and "right" in FAP names are the subject's own;
- FAPs: FAPU (fractions of the neutral face's FAP units), one column per
  FAP (``FAPS``: the 33 that are measured by default, in FAP order;
  ``fap_names()`` gives their CSV column names); NaN means unavailable;
- emotions: ``EMOTIONS`` (anger, disgust, fear, joy, sadness, surprise,
  neutral); labels are names or synonyms (happy, angry, ...), any case.

Errors are Python exceptions carrying the command line's messages: a bad
file is an ``InputError`` (a ``ValueError``) naming the file and the line;
a wrong array shape or label is a ``ValueError``; a failed write an
``OSError``. Batch work runs without the GIL.

Main entry points: ``read_landmarks``, ``read_dataset``, ``extract``,
``measure_faps``; ``load_model``, ``import_model``, ``train``, ``merge``;
``Classifier`` (the library's classifier, emotions by name) and
``FapBayesClassifier`` (a scikit-learn estimator); ``FaceLandmarker``,
``classify_image``; ``sample_faps``, ``synthesize``.
"""
from __future__ import annotations

import pathlib as _pathlib
import warnings as _warnings

import numpy as _np

from . import _fapbayes as _native
from ._fapbayes import FaceLandmarker, InputError, Model

__all__ = [
    "EMOTIONS", "FAPS", "InputError", "Model", "FaceLandmarker", "Classifier", "FapBayesClassifier", "Predictions", "Dataset", "FapTable",
    "Faces", "fap_names", "read_landmarks", "read_dataset", "extract", "measure_faps", "load_model", "import_model", "train", "merge",
    "read_image", "detect_faces", "classify_image", "Timeline", "timeline", "sample_faps", "synthesize", "__version__",
]

__version__ = _native.version()

#: The classes, in the library's order (posterior columns follow it).
EMOTIONS = tuple(_native.emotion_names())
#: The FAP numbers measured by default (the paper's Table 1), in column order.
FAPS = tuple(_native.measured_faps())

_INTENSITIES = tuple(_native.intensity_names())  # mild, strong, none, unknown: the enum's order
_EMOTION_OF_CODE = _np.array(EMOTIONS + ("",), dtype=object)  # code -1 (a failed row) -> ""
_INTENSITY_OF_CODE = _np.array(_INTENSITIES + ("",), dtype=object)

# An installed package carries its models and data in share/; from the
# build tree, the library's defaults (the source tree's models/ and data/).
_SHARE = _pathlib.Path(__file__).with_name("share")
if _SHARE.is_dir():
    import os as _os
    if not _os.environ.get("FAPBAYES_CODECS"):
        _os.environ["FAPBAYES_CODECS"] = str(_SHARE / "libfapbayes_codecs.so")


def _default_model_path(reference="own-neutral"):
    if _SHARE.is_dir():
        return str(_SHARE / "models" / ("ckplus.json" if reference == "own-neutral" else "ckplus-mean-neutral.json"))
    return _native.default_model_path(reference)


def _mean_face_path():
    return str(_SHARE / "data" / "neutral-face.csv") if _SHARE.is_dir() else ""


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - pandas is optional
        raise ImportError("to_pandas() needs pandas (Debian: apt-get install python3-pandas)") from e
    return pandas


def fap_names(faps=None):
    """CSV column names of FAPs ("f3_open_jaw", ...), of ``FAPS`` by default."""
    return _native.fap_names(list(FAPS if faps is None else faps))


def _fap_frame(values, faps, index=None):
    return _pandas().DataFrame(values, columns=fap_names(faps), index=index)


# ---------------------------------------------------------------- landmarks

def read_landmarks(path):
    """The 68 landmarks of a file, any format the command line reads.

    CK+ landmark text and iBUG ``.pts`` hold one face: an array (68, 2).
    OpenFace CSVs (rows with success 0 are left out) and dlib imglab XML
    hold several: an array (n, 68, 2). MPEG-4 feature-point files hold FPs,
    not the 68 points: an InputError (``extract`` measures them).
    """
    fmt, sets, _skipped = _native.read_landmarks(str(path))
    return sets[0] if fmt in ("ckplus", "pts") else sets


class Dataset:
    """Labelled samples: ``neutral`` and ``expressive`` landmarks (n, 68, 2)
    (neutral all NaN for a sample without a neutral frame), and per sample
    ``id``, ``subject``, ``emotion``, ``intensity``, ``gender`` (names;
    "unknown" where unlabelled). ``faps`` (n, F) when the samples were
    drawn by ``synthesize``. ``errors``: the samples that could not be read."""

    def __init__(self, d):
        self.id = list(d["id"])
        self.subject = list(d["subject"])
        self.emotion = _np.array(d["emotion"], dtype=object)
        self.intensity = _np.array(d["intensity"], dtype=object)
        self.gender = _np.array(d["gender"], dtype=object)
        self.neutral = d["neutral"]
        self.expressive = d["expressive"]
        self.faps = d.get("faps")
        self.errors = list(d.get("errors", []))
        self.skipped = d.get("skipped", 0)

    def __len__(self):
        return len(self.id)

    def has_neutral(self):
        """Per sample: True where it has a neutral frame."""
        return ~_np.isnan(self.neutral[:, 0, 0]) if len(self) else _np.zeros(0, dtype=bool)

    def to_pandas(self):
        """The labels as a DataFrame (index: id), with the drawn FAPs when there are."""
        pd = _pandas()
        frame = pd.DataFrame({"subject": self.subject, "emotion": self.emotion, "intensity": self.intensity, "gender": self.gender},
                             index=pd.Index(self.id, name="id"))
        if self.faps is not None:
            frame = frame.join(_fap_frame(self.faps, FAPS if self.faps.shape[1] == len(FAPS) else None, frame.index))
        return frame

    def __repr__(self):
        return f"<fapbayes.Dataset of {len(self)} samples, {len(self.errors)} errors>"


def _check_errors(errors, on_error, what):
    if on_error not in ("raise", "warn", "ignore"):
        raise ValueError(f"on_error: expected raise, warn or ignore, found {on_error!r}")
    if not errors or on_error == "ignore":
        return
    shown = "\n".join(errors[:10]) + (f"\n... and {len(errors) - 10} more" if len(errors) > 10 else "")
    if on_error == "raise":
        raise InputError(f"{what}: {len(errors)} samples could not be read:\n{shown}")
    import warnings
    warnings.warn(f"{what}: {len(errors)} samples could not be read (left out):\n{shown}", stacklevel=3)


def read_dataset(path, keep_unlabelled=False, on_error="raise", threads=0):
    """The samples of a CK+ root folder or a manifest CSV, with their labels.

    A sample that cannot be read is an InputError naming it (every such
    sample, in one message) with ``on_error="raise"``; "warn" or "ignore"
    leave them out (listed in ``Dataset.errors``). Returns a ``Dataset``.
    """
    d = Dataset(_native.read_dataset(str(path), keep_unlabelled, threads))
    _check_errors(d.errors, on_error, str(path))
    return d


# --------------------------------------------------------------- measurement

def measure_faps(expressive, neutral=None, measurement="ckplus-reference", as_frame=False):
    """FAPs (FAPU) of expressive faces against their neutral faces.

    ``expressive``, ``neutral``: landmarks (68, 2) or (n, 68, 2), the same
    shape; ``neutral=None`` measures against the mean neutral face (the
    mean-neutral reference). Returns an array (n, 33) in ``FAPS`` order, or
    with ``as_frame=True`` a DataFrame with the FAP column names.
    """
    values = _native.measure_faps(expressive, neutral, measurement, _mean_face_path())
    return _fap_frame(values, _native.measured_faps(measurement)) if as_frame else values


class FapTable:
    """FAP rows as ``fapbayes extract`` writes them: ``values`` (n, F),
    ``faps`` (FAP numbers of the columns), ``columns`` (their names), and per
    row ``id``, ``subject``, ``emotion``, ``intensity``, ``gender``,
    ``reference``. ``to_pandas()`` has the CSV's columns."""

    def __init__(self, d):
        self.values = d["values"]
        self.faps = list(d["faps"])
        self.columns = fap_names(self.faps)
        self.measurement = d["measurement"]
        for k in ("id", "subject"):
            setattr(self, k, list(d[k]))
        for k in ("emotion", "intensity", "gender", "reference"):
            setattr(self, k, _np.array(d[k], dtype=object))
        self.errors = list(d["errors"])
        self.skipped = d["skipped"]

    def __len__(self):
        return len(self.id)

    def to_pandas(self):
        pd = _pandas()
        frame = pd.DataFrame({"id": self.id, "subject": self.subject, "emotion": self.emotion, "intensity": self.intensity,
                              "gender": self.gender, "reference": self.reference})
        return pd.concat([frame, pd.DataFrame(self.values, columns=self.columns)], axis=1)

    def __repr__(self):
        return f"<fapbayes.FapTable of {len(self)} rows x {len(self.faps)} FAPs>"


def extract(path, measurement="ckplus-reference", on_error="raise", threads=0):
    """The FAP rows of a dataset (CK+ root, manifest) or of a FAP table,
    measured as ``fapbayes extract`` does (the same numbers). Returns a ``FapTable``."""
    t = FapTable(_native.extract(str(path), measurement, True, threads, _mean_face_path()))
    _check_errors(t.errors, on_error, str(path))
    return t


# -------------------------------------------------------------------- models

def load_model(path=None, reference="own-neutral"):
    """A model file; without a path the shipped default of the reference
    (own-neutral: ckplus.json, mean-neutral: ckplus-mean-neutral.json)."""
    return Model.load(str(path) if path is not None else _default_model_path(reference))


def import_model(path, reference="own-neutral", measurement="ckplus-reference", notes=""):
    """Published statistics as a model: a ckplus-2 folder (cells.csv +
    scatter.csv, for the given reference) or a statistics CSV (the paper's Table 2)."""
    return Model.import_statistics(str(path), reference, measurement, notes)


def train(X, emotion, gender=None, intensity="strong", faps=None, measurement="ckplus-reference", reference="own-neutral", scatter=True):
    """A model trained on FAP rows X (n, F; FAPU, NaN = unavailable).

    ``emotion``: one label per row (names or synonyms); ``gender``: None
    (unknown), one label, or one per row; ``intensity``: "mild", "strong"
    (the default for every row) or per row ("none" for neutral rows).
    ``faps``: the FAP numbers of X's columns (``FAPS`` by default).
    ``scatter=False`` trains per-FAP statistics only (diagonal covariance).
    Unavailable values, as the command line's ``train``: with scatter
    matrices a row with NaN is left out (a UserWarning counts them: the
    shared covariance needs complete rows); without, every available value
    counts.
    """
    if scatter:
        values = _np.asarray(X, dtype=_np.float64)
        if values.ndim == 2 and values.shape[0] > 0:
            left_out = int(_np.isnan(values).any(axis=1).sum())
            if 0 < left_out < values.shape[0]:
                _warnings.warn(f"{left_out} training rows with NaN left out: the shared covariance needs complete rows "
                              "(scatter=False, covariance='diagonal', uses every available value)", UserWarning, stacklevel=2)
    return _native.train(X, list(emotion) if not isinstance(emotion, str) else emotion, gender, intensity,
                         list(FAPS if faps is None else faps), measurement, reference, scatter)


def merge(models):
    """Models trained on disjoint data, merged exactly (cells and scatter matrices)."""
    return _native.merge(list(models))


# ------------------------------------------------------------ classification

class Predictions:
    """Predictions of a batch: ``emotion`` and ``intensity`` (names per row;
    "" where a row failed), ``posterior`` and ``log_posterior`` (n, K) in
    ``columns`` order, ``errors`` [(row, message)] for rows that failed.
    ``to_pandas()`` has the command line's CSV columns (id, true, predicted,
    intensity, reference, p_...)."""

    def __init__(self, d, reference="own-neutral", ids=None, true=None, boxes=None):
        self.emotion_code = d["emotion"]
        self.emotion = _EMOTION_OF_CODE[self.emotion_code]
        self.intensity = _INTENSITY_OF_CODE[d["intensity"]]
        self.posterior = d["posterior"]
        self.log_posterior = d["log_posterior"]
        self.columns = list(d["columns"])
        self.errors = list(d["errors"])
        self.reference = reference
        self.ids = ids
        self.true = true
        self.boxes = boxes

    def __len__(self):
        return len(self.emotion)

    def to_pandas(self):
        pd = _pandas()
        n = len(self)
        frame = pd.DataFrame({
            "id": list(self.ids) if self.ids is not None else [str(k) for k in range(n)],
            "true": list(self.true) if self.true is not None else ["unknown"] * n,
            "predicted": self.emotion,
            "intensity": self.intensity,
            "reference": [self.reference] * n,
        })
        probs = pd.DataFrame(self.posterior, columns=["p_" + c for c in self.columns])
        return pd.concat([frame, probs], axis=1)

    def __repr__(self):
        return f"<fapbayes.Predictions of {len(self)} rows, {len(self.errors)} failed>"


class Classifier:
    """The library's Gaussian Bayes classifier of a model, emotions by name.

    ``covariance``: "shared" (one covariance per intensity, the default for
    models with scatter matrices) or "diagonal" (the paper's naive Bayes);
    ``priors``: "uniform" or "trained"; ``var_smoothing``: the variance
    floor's fraction of the largest variance; ``variance``: "sample" (n - 1)
    or "ml" (m2 / n, as scikit-learn's GaussianNB); ``rda_alpha``: with
    covariance "rda", the weight of the shared covariance in each class's
    blend, in (0, 1] (1: the shared model; the command line's --rda-alpha).
    """

    def __init__(self, model=None, covariance=None, priors="uniform", var_smoothing=1e-9, variance="sample", rda_alpha=0.5):
        if model is None:
            model = load_model()
        elif not isinstance(model, Model):
            model = load_model(model)
        self._native = _native.Classifier(model, covariance or "", priors, float(var_smoothing), variance, float(rda_alpha))

    @property
    def classes(self):
        """The model's classes, in the library's order."""
        return self._native.classes

    @property
    def covariance(self):
        return self._native.covariance

    @property
    def rda_alpha(self):
        """The shared covariance's weight in covariance "rda"'s blends."""
        return self._native.rda_alpha

    @property
    def model(self):
        return self._native.model

    @property
    def reference(self):
        return self._native.model.provenance["reference"]

    def classify(self, X, gender=None, intensity=None, ids=None, true=None):
        """Posteriors and predictions for FAP rows X (n, F in the model's FAP
        order). ``gender``/``intensity``: None (unknown), one label or one per
        row. ``ids``/``true``: optional, carried into ``to_pandas()``."""
        return Predictions(self._native.classify(X, gender, intensity), self.reference, ids, true)

    def predict(self, X, gender=None, intensity=None):
        """The most probable emotion of each row (names)."""
        return self._native.predict(X, gender, intensity, _EMOTION_OF_CODE)

    def classify_faces(self, faces, measurement="ckplus-reference", where="image"):
        """Faces (k, 68, 2) without a neutral frame, measured against the mean
        neutral face and classified (a mean-neutral model is the right one)."""
        return Predictions(self._native.classify_faces(faces, measurement, _mean_face_path(), where), self.reference)

    def __repr__(self):
        return f"<fapbayes.Classifier {self._native.description}, classes {', '.join(self.classes)}>"


# ------------------------------------------------------------------ detection

class Faces:
    """Faces found in an image: ``landmarks`` (k, 68, 2), ``boxes`` (k, 4) as
    (left, top, width, height), ``scores`` (k,), largest face first."""

    def __init__(self, d):
        self.landmarks = d["landmarks"]
        self.boxes = d["boxes"]
        self.scores = d["scores"]

    def __len__(self):
        return len(self.scores)

    def __repr__(self):
        return f"<fapbayes.Faces: {len(self)}>"


def read_image(path):
    """A JPEG, PNG or BMP photograph as an RGB uint8 array (H, W, 3), as the
    command line reads it (EXIF orientation applied; at most 200 megapixels)."""
    return _native.read_image(str(path))


_landmarker = None


def _default_landmarker():
    global _landmarker
    if _landmarker is None:
        _landmarker = FaceLandmarker()
    return _landmarker


def detect_faces(image, landmarker=None, name="image"):
    """Faces and their 68 landmarks in a uint8 image (H, W) or (H, W, 3)
    (RGB or BGR: detection reads the mean of the channels, so both give the
    same faces). ``landmarker``: a ``FaceLandmarker`` (loading dlib's shape
    predictor takes about a second; by default one is loaded once and kept)."""
    return Faces((landmarker or _default_landmarker()).detect(image, name))


def classify_image(image, landmarker=None, classifier=None, name="image"):
    """The emotion of every face of an image, against the mean neutral face.
    ``classifier``: by default the shipped mean-neutral model's. Returns
    ``Predictions`` with ``boxes``."""
    faces = detect_faces(image, landmarker, name)
    classifier = classifier or Classifier(load_model(reference="mean-neutral"))
    p = classifier.classify_faces(faces.landmarks, where=name)
    p.boxes = faces.boxes
    p.ids = [f"{name} face {k + 1}" for k in range(len(faces))]
    return p


# ------------------------------------------------------------------ timelines

class Timeline:
    """A per-frame emotion timeline, as ``fapbayes timeline`` makes it: per
    frame ``time``, ``status`` (read or missing), ``emotion`` and
    ``intensity`` (the filtered ones), ``posterior`` (T, 7: the filter's, in
    ``columns`` order: the six emotions and neutral), ``raw`` (the
    classifier's; NaN where a frame was not classified), ``faps`` (T, 33);
    ``events``: runs of one emotion with onset, apex and offset (seconds and
    frames); ``neutral_frames``: the frames the neutral (a stream: any of
    its estimates) was made of; per frame ``neutral_used`` (one of them)
    and ``neutral_n`` (how many frames the neutral it was measured against
    was made of). ``to_pandas()`` has the CLI's columns."""

    def __init__(self, d, source):
        self.source = source
        self.time = d["time"]
        self.emotion = _EMOTION_OF_CODE[d["emotion"]]
        self.intensity = _INTENSITY_OF_CODE[d["intensity"]]
        self.posterior = d["posterior"]
        self.raw = d["raw"]
        self.faps = d["faps"]
        self.status = _np.array(d["status"], dtype=object)
        self.errors = list(d["errors"])
        self.events = list(d["events"])
        self.columns = list(d["columns"])
        self.neutral_frames = list(d["neutral_frames"])
        self.neutral_used = d["neutral_used"]
        self.neutral_n = d["neutral_n"]
        self.reference = d["reference"]

    def __len__(self):
        return len(self.time)

    def to_pandas(self, faps=False):
        pd = _pandas()
        n = len(self)
        frame = pd.DataFrame({"source": [self.source] * n, "face_id": [0] * n, "frame": _np.arange(1, n + 1), "time": self.time,
                              "status": self.status, "fit": [_np.nan] * n, "neutral_used": self.neutral_used.astype(int),
                              "neutral_n": self.neutral_n, "emotion": self.emotion, "intensity": self.intensity})
        parts = [frame, pd.DataFrame(self.posterior, columns=["p_" + c for c in self.columns]),
                 pd.DataFrame(self.raw, columns=["raw_" + c for c in self.columns])]
        if faps:
            parts.append(_fap_frame(self.faps, FAPS))
        return pd.concat(parts, axis=1)

    def __repr__(self):
        return f"<fapbayes.Timeline of {len(self)} frames, {len(self.events)} events>"


def timeline(landmarks, times=None, fps=25.0, neutral="auto", stay=0.5, lag=-1, model=None, mean_model=None, source="arrays"):
    """The emotion timeline of a landmark sequence (frames, 68, 2) (a frame
    all NaN: no face), with ``times`` (seconds, one per frame) or ``fps``.
    ``neutral``: "auto", "first", "first:K", "mean" or a landmark file (see
    the README); ``stay``: the probability of keeping an emotion over one
    second; ``lag``: -1 smooths over the whole sequence, N >= 0 filters as
    a stream with a delay of N frames. ``model``/``mean_model``: the
    own-neutral and mean-neutral models (the shipped ones by default)."""
    return Timeline(_native.timeline(landmarks, times, float(fps), str(neutral), float(stay), int(lag), model, mean_model,
                                     "ckplus-reference", _mean_face_path(), source), source)


# ------------------------------------------------------------------ synthesis

def sample_faps(model, emotion, n, gender="unknown", intensity="strong", seed=1, within_range=False):
    """n FAP rows (FAPU) drawn from a model's cell (its full Gaussian when the
    model has scatter matrices); ``within_range`` truncates each FAP to the
    paper's variation range."""
    return _native.sample_faps(model, emotion, int(n), gender, intensity, int(seed), bool(within_range))


def synthesize(model=None, per_class=10, subjects=5, gender=None, intensity=None, noise=0.0, pose=False, within_range=False, seed=1,
               face_size=200.0, reference="own-neutral"):
    """A synthetic labelled dataset, as ``fapbayes synth`` draws it: FAPs from
    the model, faces from the neutral-face model, landmarks with optional
    noise (pixels) and head pose. Returns a ``Dataset`` with ``faps``."""
    if model is None:
        model = load_model(reference=reference)
    return Dataset(_native.synthesize(model, "model", per_class, subjects, gender, intensity, float(noise), bool(pose), bool(within_range),
                                      int(seed), float(face_size), reference, _mean_face_path()))


from ._estimator import FapBayesClassifier  # noqa: E402  (needs the names above)
