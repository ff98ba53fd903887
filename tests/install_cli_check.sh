#!/bin/sh
# `cmake --install` puts a working CLI under the prefix: installed into a
# scratch root (DESTDIR) and run from elsewhere, it reads the models, data
# and modules installed beside it (core/paths.hpp), not the source tree's.
set -eu
build=$1 source=$2
dest=$(mktemp -d)
trap 'rm -rf "$dest"' EXIT
DESTDIR="$dest" cmake --install "$build" > "$dest/install.log"
exe=$(find "$dest" -path '*/bin/fapbayes' -type f | head -n 1)
if [ -z "$exe" ]; then echo "no bin/fapbayes under $dest" >&2; cat "$dest/install.log" >&2; exit 1; fi
prefix=$(dirname "$(dirname "$exe")")
for f in share/fapbayes/models/ckplus.json share/fapbayes/models/ckplus-mean-neutral.json share/fapbayes/data/neutral-face.csv \
         lib/fapbayes/libfapbayes_codecs.so lib/fapbayes/libfapbayes_video.so; do
  [ -f "$prefix/$f" ] || { echo "not installed: $prefix/$f" >&2; exit 1; }
done
cd "$dest"
manifest="$source/data/synthetic-ckplus/synthetic-manifest.csv"
with_shipped=$("$exe" classify "$manifest" 2>&1 >/dev/null | grep '^accuracy')
# The installed default model replaced by another: the installed binary must read that one.
cp "$source/models/paper-table2.json" "$prefix/share/fapbayes/models/ckplus.json"
with_other=$("$exe" classify "$manifest" 2>&1 >/dev/null | grep '^accuracy' || true)
if [ "$with_shipped" = "$with_other" ]; then
  echo "the installed binary did not read its installed default model: '$with_shipped' both times" >&2
  exit 1
fi
# Images need the codec module, which the installed binary looks for in its
# lib/fapbayes before the build tree's (codec/codec.cpp).
cp "$source/models/ckplus.json" "$prefix/share/fapbayes/models/ckplus.json"
photo=$(ls "$source"/data/photos/*.jpg | head -n 1)
"$exe" detect "$photo" -o "$dest/faces" > "$dest/detect.log" 2>&1 || { cat "$dest/detect.log" >&2; exit 1; }
[ -n "$(ls "$dest/faces")" ] || { echo "detect wrote nothing" >&2; exit 1; }
echo "installed CLI works: $exe ($with_shipped; with another model: $with_other)"
