#!/usr/bin/env bash
# Writes the fuzz corpus of the checkpoint reader (tests/fuzz/fuzz_checkpoint.cpp):
# the checkpoints of the small scenes in scenes/ (dry, wet, with a gas), each run with
# one and with two threads, into corpus/. Run again when the checkpoint layout or a
# model version of these scenes changes.
#   bash tests/data/fuzz_checkpoint/make_corpus.sh [build/bin/wetbed]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
wetbed="${1:-$here/../../../build/bin/wetbed}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rm -rf "$here/corpus"
mkdir -p "$here/corpus"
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
