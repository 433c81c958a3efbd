#!/usr/bin/env bash
# docs/scenario.md must be exactly what the parameter declarations generate.
set -euo pipefail
bin=$1; src=$2
if ! diff -u "$src/docs/scenario.md" <("$bin" docs scenario); then
  echo "docs/scenario.md is out of date: run scripts/gen-docs.sh" >&2
  exit 1
fi
echo "docs/scenario.md is up to date"
