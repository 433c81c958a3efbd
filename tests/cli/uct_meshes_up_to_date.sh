#!/usr/bin/env bash
# The meshes of examples/uct_from_stl/ must be exactly what
# scripts/make-uct-meshes.py writes (and the STL corpus what its script writes).
set -euo pipefail
bin=$1; src=$2
command -v python3 >/dev/null || { echo "python3 not found: skipped"; exit 77; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
python3 "$src/scripts/make-uct-meshes.py" "$tmp/uct"
for f in specimen.stl bottom_plate.stl top_plate.stl; do
  cmp "$src/examples/uct_from_stl/$f" "$tmp/uct/$f" ||
    { echo "examples/uct_from_stl/$f is out of date: run scripts/make-uct-meshes.py" >&2; exit 1; }
done
cp "$src/tests/data/stl/make_corpus.py" "$tmp/"
python3 "$tmp/make_corpus.py"
for f in "$src"/tests/data/stl/*.stl "$src"/tests/data/stl/*.txt; do
  cmp "$f" "$tmp/$(basename "$f")" ||
    { echo "tests/data/stl/$(basename "$f") is out of date: run tests/data/stl/make_corpus.py" >&2; exit 1; }
done
echo "example meshes and STL corpus are up to date"
