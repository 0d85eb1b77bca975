#!/usr/bin/env bash
# Writes the fuzz corpus of the checkpoint reader (tests/fuzz/fuzz_checkpoint.cpp):
# the checkpoints of the small scenes in scenes/ (dry, wet, with a gas, with a gas and
# most analysis models), each run with one and with two threads, into corpus/. Run again when the checkpoint layout or a
# model version of these scenes changes. Files crash_*.wbck (inputs that once crashed
# the reader, kept as regression cases) are left as they are.
#   bash tests/data/fuzz_checkpoint/make_corpus.sh [build/bin/wetbed]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
wetbed="${1:-$here/../../../build/bin/wetbed}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$here/corpus"
find "$here/corpus" -name '*.wbck' ! -name 'crash_*' -delete
for scene in "$here"/scenes/*.json; do
  name="$(basename "$scene" .json)"
  for threads in 1 2; do
    "$wetbed" run "$scene" --out "$work/$name.$threads" --threads "$threads" --quiet >/dev/null
    for c in "$work/$name.$threads"/checkpoints/*.wbck; do
      cp "$c" "$here/corpus/$name.t$threads.$(basename "$c")"
    done
  done
done
ls -l "$here/corpus"
