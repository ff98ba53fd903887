"""Reading, measuring, models, detection and synthesis as arrays, against
values typed in or computed here independently (numpy, json)."""
import json

import numpy as np
import pytest

import fapbayes


def mean_face(source):
    """data/neutral-face.csv's mean shape, read with numpy (point,x,y,sd_x,sd_y)."""
    rows = [l.split(",") for l in open(source / "data" / "neutral-face.csv") if l.strip() and not l.startswith("#")]
    rows = [r for r in rows if r[0].strip().isdigit()]
    return np.array([[float(r[1]), float(r[2])] for r in sorted(rows, key=lambda r: int(r[0]))])


def test_read_landmarks_formats(tmp_path):
    pts = np.array([[10.0 + k, 200.5 - 2 * k] for k in range(68)])
    f = tmp_path / "a.pts"
    f.write_text("version: 1\nn_points: 68\n{\n" + "".join(f"{x} {y}\n" for x, y in pts) + "}\n")
    np.testing.assert_array_equal(fapbayes.read_landmarks(f), pts)
    ck = tmp_path / "a_landmarks.txt"
    ck.write_text("".join(f"   {x:.7e}   {y:.7e}\n" for x, y in pts))
    np.testing.assert_allclose(fapbayes.read_landmarks(ck), pts, rtol=1e-7)
    # OpenFace 2.x: spaces after commas; the success-0 row is left out
    header = "frame, face_id, timestamp, confidence, success, " + ", ".join(f"x_{k}" for k in range(68)) + ", " + ", ".join(f"y_{k}" for k in range(68))
    row = lambda fr, ok, d: f"{fr}, 0, {fr * 0.04:.3f}, 0.98, {ok}, " + ", ".join(str(x + d) for x in pts[:, 0]) + ", " + ", ".join(str(y) for y in pts[:, 1])
    of = tmp_path / "video.csv"
    of.write_text("\n".join([header, row(1, 1, 0), row(2, 0, 0), row(3, 1, 5)]) + "\n")
    sets = fapbayes.read_landmarks(of)
    assert sets.shape == (2, 68, 2)
    np.testing.assert_array_equal(sets[1, :, 0], pts[:, 0] + 5)


def test_measurement_conventions(source):
    face = mean_face(source)
    assert face.shape == (68, 2)
    expressive = face.copy()
    expressive[57, 1] += 4.0  # the lower lip's midpoint 4 pixels down (image y grows downwards)
    X = fapbayes.measure_faps(expressive, face)
    assert X.shape == (1, 33)
    # its own neutral: every FAP 0; a shifted copy of the pair: the same FAPs (rigid motion removed)
    np.testing.assert_allclose(fapbayes.measure_faps(face, face), 0, atol=1e-9)
    np.testing.assert_allclose(fapbayes.measure_faps(expressive + [7.0, -3.0], face), X, rtol=1e-9, atol=1e-9)
    # without a neutral: against the mean face, which is this file's mean shape
    np.testing.assert_allclose(fapbayes.measure_faps(expressive), X, rtol=1e-12, atol=1e-12)
    frame = fapbayes.measure_faps(expressive, face, as_frame=True)
    assert list(frame.columns) == fapbayes.fap_names() and fapbayes.fap_names()[:2] == ["f3_open_jaw", "f4_lower_t_midlip"]


def test_model_arrays_match_the_file(source):
    path = source / "models" / "ckplus.json"
    raw = json.load(open(path))
    m = fapbayes.load_model(path)
    cells = m.cells()
    assert len(cells["keys"]) == len(raw["cells"]) == 12
    assert m.fap_names == raw["faps"]
    for cell in raw["cells"]:
        k = cells["keys"].index((cell["emotion"], cell["gender"], cell["intensity"]))
        for col, name in enumerate(raw["faps"]):
            for field in ("n", "mean", "m2", "sd"):
                assert cells[field][k, col] == cell["stats"][name][field]
        S = m.scatter(cell["emotion"], cell["gender"], cell["intensity"])
        np.testing.assert_array_equal(S[np.triu_indices(33)], np.concatenate(cell["scatter"]))
        np.testing.assert_array_equal(S, S.T)


def test_train_merge_is_exact():
    rng = np.random.default_rng(4)
    X = rng.normal(0, 30, size=(200, 33))
    y = np.repeat(["joy", "fear"], 100)
    g = np.tile(["female", "male"], 100)
    whole = fapbayes.train(X, y, gender=g)
    merged = fapbayes.merge([fapbayes.train(X[:77], y[:77], gender=g[:77]), fapbayes.train(X[77:], y[77:], gender=g[77:])])
    a, b = whole.cells(), merged.cells()
    assert a["keys"] == b["keys"]
    np.testing.assert_allclose(b["mean"], a["mean"], rtol=1e-12)
    np.testing.assert_allclose(b["m2"], a["m2"], rtol=1e-10)
    # and the numbers are the data's: mean and m2 of the joy/mixt/strong cell, by numpy
    k = a["keys"].index(("joy", "mixt", "strong"))
    np.testing.assert_allclose(a["mean"][k], X[:100].mean(axis=0), rtol=1e-12)
    np.testing.assert_allclose(a["m2"][k], ((X[:100] - X[:100].mean(axis=0)) ** 2).sum(axis=0), rtol=1e-10)
    np.testing.assert_allclose(whole.scatter("joy"), np.cov(X[:100].T) * 99, rtol=1e-9)


def test_synthesis_round_trip_and_sampling():
    s = fapbayes.synthesize(per_class=3, subjects=2, seed=9)
    assert len(s) == 18 and s.faps.shape == (18, 33)
    np.testing.assert_allclose(fapbayes.measure_faps(s.expressive, s.neutral), s.faps, atol=1e-6)
    free = fapbayes.synthesize(per_class=2, subjects=2, seed=9, reference="mean-neutral")
    assert not free.has_neutral().any()
    np.testing.assert_allclose(fapbayes.measure_faps(free.expressive), free.faps, atol=1e-6)
    m = fapbayes.load_model()
    a = fapbayes.sample_faps(m, "joy", 20000, seed=5)
    np.testing.assert_array_equal(a, fapbayes.sample_faps(m, "joy", 20000, seed=5))
    cells = m.cells()
    k = cells["keys"].index(("joy", "mixt", "strong"))
    # drawn from the cell's mean and the strong cells' pooled covariance, whose
    # diagonal (the shrinkage keeps it) is sum of scatters / (sum of n - cells)
    strong = [key for key in cells["keys"] if key[1] == "mixt" and key[2] == "strong"]
    pooled = sum(m.scatter(*key) for key in strong) / (sum(cells["n"][cells["keys"].index(key), 0] for key in strong) - len(strong))
    sd = np.sqrt(np.diag(pooled))
    assert np.all(np.abs(a.mean(axis=0) - cells["mean"][k]) < 5 * sd / np.sqrt(20000))
    np.testing.assert_allclose(a.std(axis=0, ddof=1), sd, rtol=0.03)
    np.testing.assert_allclose(np.corrcoef(a.T)[11, 12], pooled[11, 12] / (sd[11] * sd[12]), atol=0.05)


@pytest.fixture(scope="module")
def landmarker():
    return fapbayes.FaceLandmarker()


def test_detection_on_arrays(landmarker, source, cli, tmp_path):
    photo = source / "data" / "photos" / "Tom_Cruise_avp_2014_4.jpg"
    rgb = fapbayes.read_image(photo)
    assert rgb.dtype == np.uint8 and rgb.ndim == 3 and rgb.shape[2] == 3
    faces = fapbayes.detect_faces(rgb, landmarker)
    assert len(faces) >= 1 and faces.landmarks.shape == (len(faces), 68, 2) and faces.boxes.shape == (len(faces), 4)
    # the channel order does not matter (detection reads the channels' mean); a strided view is read too
    np.testing.assert_array_equal(fapbayes.detect_faces(rgb[:, :, ::-1], landmarker).landmarks, faces.landmarks)
    # the command line's detect gives the same points
    cli("detect", photo, "-o", tmp_path / "out")
    first = sorted((tmp_path / "out").glob("*_face1.pts"))[0]
    np.testing.assert_array_equal(fapbayes.read_landmarks(first), faces.landmarks[0])
    with pytest.raises(ValueError, match="dtype uint8"):
        landmarker.detect(rgb.astype(np.float32))
    with pytest.raises(ValueError, match=r"shape \(H, W\) or \(H, W, 3\)"):
        landmarker.detect(np.zeros((5, 5, 4), dtype=np.uint8))
    assert len(fapbayes.detect_faces(np.zeros((80, 80), dtype=np.uint8), landmarker)) == 0
