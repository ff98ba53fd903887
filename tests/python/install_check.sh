#!/bin/sh
# `cmake --install` puts a working package into site-packages: installed
# into a scratch root (DESTDIR), imported from there, away from the source
# and build trees, it finds its own models, data and image codecs.
set -eu
build=$1 python=$2 source=$3
dest=$(mktemp -d)
trap 'rm -rf "$dest"' EXIT
DESTDIR="$dest" cmake --install "$build" > "$dest/install.log"
init=$(find "$dest" -path '*-packages/fapbayes/__init__.py' | head -n 1)
if [ -z "$init" ]; then echo "no fapbayes/__init__.py under $dest" >&2; cat "$dest/install.log" >&2; exit 1; fi
site=$(dirname "$(dirname "$init")")
cp "$source/data/photos/2009_004587.jpg" "$dest/photo.jpg"
cd "$dest"
PYTHONPATH="$site" FAPBAYES_CODECS= "$python" - "$dest" <<'PY'
import sys
import numpy as np
import fapbayes
dest = sys.argv[1]
assert fapbayes.__file__.startswith(dest), fapbayes.__file__
for reference in ("own-neutral", "mean-neutral"):
    path = fapbayes._default_model_path(reference)
    assert path.startswith(dest), path
    fapbayes.load_model(reference=reference)
assert fapbayes._mean_face_path().startswith(dest)
image = fapbayes.read_image(dest + "/photo.jpg")
assert image.ndim == 3 and image.shape[2] == 3
p = fapbayes.classify_image(image)
assert len(p) >= 1 and np.allclose(p.posterior.sum(axis=1), 1)
print("installed package works:", fapbayes.__file__, len(p), "faces")
PY
