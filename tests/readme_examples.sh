#!/bin/sh
# The README's three commands run as written (from the repository's root,
# ./build/fapbayes standing for the binary under test), and each prints
# the figure the README gives for it.
set -eu
binary=$1 source=$2
cd "$source"
block=$(awk '/^## Three commands/{on=1} on && /^```sh/{inside=1; next} inside && /^```/{exit} inside{print}' README.md)
[ "$(printf '%s\n' "$block" | grep -c '^./build/fapbayes ')" -eq 3 ] || { echo "expected 3 commands under '## Three commands', found: $block" >&2; exit 1; }
# The figure each command must print, as the README states it (typed here, and looked for in both).
set -- "accuracy: 0.9167 (44 of 48" "accuracy 0.7500" "101 frames"
printf '%s\n' "$block" | while IFS= read -r line; do
  figure=$1
  shift
  grep -qF "\`$figure" README.md || { echo "the README no longer states '$figure'" >&2; exit 1; }
  command=$(printf '%s' "$line" | sed "s#^./build/fapbayes#$binary#")
  output=$(sh -c "$command" 2>&1) || { echo "failed: $line" >&2; printf '%s\n' "$output" >&2; exit 1; }
  printf '%s\n' "$output" | grep -qF "$figure" || { echo "'$line' did not print '$figure':" >&2; printf '%s\n' "$output" >&2; exit 1; }
  echo "ok: $line -> $figure"
done
