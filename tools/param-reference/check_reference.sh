#!/bin/sh
# app.param_reference_current: regenerates the parameter reference into the build tree and fails
# when the committed docs/parameters-reference.md differs from it (docs/parameters.md, "Reference").
#   check_reference.sh GENERATOR COMMITTED_FILE OUT_FILE
set -u
if [ $# -ne 3 ]; then
  echo "usage: check_reference.sh GENERATOR COMMITTED_FILE OUT_FILE" >&2
  exit 2
fi
gen=$1
committed=$2
out=$3
if ! "$gen" --output "$out"; then
  echo "check_reference.sh: $gen failed (see above)" >&2
  exit 1
fi
if [ ! -f "$committed" ]; then
  echo "docs/parameters-reference.md is missing: run cmake --build build/host-release --target param-reference" >&2
  exit 1
fi
if ! cmp -s "$committed" "$out"; then
  echo "docs/parameters-reference.md is out of date: run cmake --build build/host-release --target param-reference" >&2
  echo "(generated: $out; the first differences:)" >&2
  diff -u "$committed" "$out" | head -n 40 >&2
  exit 1
fi
echo "docs/parameters-reference.md is current ($(wc -l < "$out") lines)"
