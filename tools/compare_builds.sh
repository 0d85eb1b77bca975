#!/usr/bin/env bash
# tools/compare_builds.sh NEW_WETBED BASE_WETBED [WORKDIR]
#
# Are two builds' results bitwise the same? Runs a dry bed (2 threads, and 1 thread), a wet
# bed with bridges and a spout with gas, each with both binaries, and compares every output
# file byte for byte (energy, trajectory, collisions, bridges, pressure_drop CSVs and the
# VTK snapshots), except the timing outputs and the log; summary.json and resolved.json are
# compared after dropping what a build or a machine changes (timings, library paths,
# versions). Prints IDENTICAL or DIFFERENT per case and exits 1 if any differs. For a
# refactoring that must not change results (a base build from `git worktree add`):
#   bash tools/compare_builds.sh build/bin/wetbed BASE_CHECKOUT/build/bin/wetbed
# Outputs go to WORKDIR (default: a new folder under /tmp), the base's are kept there and
# reused when WORKDIR is given again.
set -uo pipefail
[[ $# -ge 2 ]] || { sed -n '2,14p' "$0"; exit 2; }
NEW=$(readlink -f "$1"); BASE=$(readlink -f "$2")
SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"  # the scenes of this checkout
ROOT="${3:-$(mktemp -d /tmp/wetbed-compare.XXXXXX)}"; mkdir -p "$ROOT"
tag=new
cases=(
  "dry|configs/demo/column_collapse.json|2|time.end=0.1|effects.analysis=[{\"model\":\"energy\",\"every\":0.005},{\"model\":\"trajectory\",\"every\":0.01,\"ids\":[0,7,100,300]},{\"model\":\"vtk\",\"every\":0.025},{\"model\":\"collisions\",\"every\":0.01}]"
  "dry1|configs/demo/column_collapse.json|1|time.end=0.02|effects.analysis=[{\"model\":\"energy\",\"every\":0.002},{\"model\":\"trajectory\",\"every\":0.01,\"ids\":[0,7,100,300]},{\"model\":\"vtk\",\"every\":0.025}]"
  "wet|configs/bench/settled_bed_wet.json|2|time.end=0.02|effects.analysis=[{\"model\":\"energy\",\"every\":0.001},{\"model\":\"bridges\",\"every\":0.002},{\"model\":\"trajectory\",\"every\":0.005,\"ids\":[0,7,100,300]},{\"model\":\"vtk\",\"every\":0.005}]"
  "spout|configs/demo/spout_demo.json|2|time.end=0.05|effects.analysis=[{\"model\":\"energy\",\"every\":0.005},{\"model\":\"pressure_drop\",\"every\":0.001},{\"model\":\"trajectory\",\"every\":0.01,\"ids\":[0,7,100,300]},{\"model\":\"vtk\",\"every\":0.025}]"
)
run_case() {  # bin outdir scene threads sets...
  local bin=$1 out=$2 scene=$3 th=$4; shift 4
  local args=(); for s in "$@"; do args+=(--set "$s"); done
  (cd "$SRC" && "$bin" run "$scene" --out "$out" --threads "$th" --overwrite --quiet "${args[@]}" >"$out.stdout" 2>&1) || {
    echo "run failed: $bin $scene (see $out.stdout)"; tail -5 "$out.stdout"; return 1; }
}
cmpjson() {  # a b: JSON equal after dropping volatile keys
  /usr/bin/python3 - "$1" "$2" <<'PY'
import json, sys, re
vol = re.compile(r'(^stages$|library|share|ns_|second|time|wall|cpu|rate|path|file|date|host|version|_per_|timing|threads_|started|finished|elapsed|memory|rss|out$|output)', re.I)
def clean(x):
    if isinstance(x, dict):
        return {k: clean(v) for k, v in x.items() if not vol.search(k)}
    if isinstance(x, list):
        return [clean(v) for v in x]
    return x
a, b = (clean(json.load(open(f))) for f in sys.argv[1:3])
sys.exit(0 if a == b else 1)
PY
}
rc=0
for c in "${cases[@]}"; do
  IFS='|' read -r name scene th set1 set2 <<<"$c"
  b="$ROOT/base/$name"; n="$ROOT/new-$tag/$name"
  mkdir -p "$ROOT/base" "$ROOT/new-$tag"
  if [[ ! -f "$b/summary.json" ]]; then run_case "$BASE" "$b" "$scene" "$th" "$set1" "$set2" || { rc=1; continue; }; fi
  rm -rf "$n"; run_case "$NEW" "$n" "$scene" "$th" "$set1" "$set2" || { rc=1; continue; }
  diffs=()
  while IFS= read -r f; do
    rel=${f#"$b"/}
    case "$rel" in timing.csv|timing.md|wetbed.log|*.stdout) continue ;; esac
    if [[ ! -f "$n/$rel" ]]; then diffs+=("missing:$rel"); continue; fi
    case "$rel" in
      summary.json|resolved.json) cmpjson "$b/$rel" "$n/$rel" || diffs+=("$rel") ;;
      *) cmp -s "$b/$rel" "$n/$rel" || diffs+=("$rel") ;;
    esac
  done < <(find "$b" -type f | sort)
  nfiles=$(find "$b" -type f | wc -l)
  if [[ ${#diffs[@]} -eq 0 ]]; then echo "$name: IDENTICAL ($nfiles files)"; else echo "$name: DIFFERENT: ${diffs[*]}"; rc=1; fi
done
exit $rc
