#!/usr/bin/env bash
# Wet vs dry on the settled bed: the cost of liquid bridges per particle-step.
#
#   bash bench/wet_bench.sh
#
# Times the settled state of bench/run_bench.sh (prepared there: `bash bench/run_bench.sh
# prep`, cached as $BENCH_DIR/settled_state.json) twice per repetition, interleaved: dry
# as it is, and wet with effects.cohesion of configs/bench/settled_bed_wet.json (1 %
# liquid, the default bridge law). Same state, same steps, same threads (1 thread pinned
# to one core with taskset, like run_bench.sh). Figure: summary.json
# particle_steps_per_second (time loop only). Writes $RESULTS_DIR/wet_bench.md: medians
# [min-max], the ratio dry/wet of the medians (= wet cost per particle-step over dry)
# and the per-stage table (ns per pair or particle per step) of the median runs.
#
# variables: NSTEPS (2000), NREP (3), THREADS (1), BENCH_DIR (/tmp/wetbed_bench),
#   RESULTS_DIR (bench/results), WETBED (build/bin/wetbed), WET_SCENE
#   (configs/bench/settled_bed_wet.json), COHESION_MODEL (the scene's model; e.g.
#   test_bridge with PLUGIN_PATH=build/tests/wet/plugins to time the test law),
#   PLUGIN_PATH (extra plugin folder, added to the scene's search paths)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PY=/usr/bin/python3
WETBED="${WETBED:-$ROOT/build/bin/wetbed}"
NSTEPS="${NSTEPS:-2000}"
NREP="${NREP:-3}"
THREADS="${THREADS:-1}"
BENCH_DIR="${BENCH_DIR:-/tmp/wetbed_bench}"
RESULTS_DIR="${RESULTS_DIR:-$ROOT/bench/results}"
WET_SCENE="${WET_SCENE:-$ROOT/configs/bench/settled_bed_wet.json}"
STATE="$BENCH_DIR/settled_state.json"
die() { echo "wet_bench.sh: ERROR: $*" >&2; exit 1; }
[[ -x "$WETBED" ]] || die "$WETBED not found: build first"
[[ -f "$STATE" ]] || die "no $STATE: run 'bash bench/run_bench.sh prep' first"
mkdir -p "$BENCH_DIR/wet_runs" "$RESULTS_DIR"

cohesion="$("$PY" - "$WET_SCENE" "${COHESION_MODEL:-}" <<'PY'
import json, sys
c = json.load(open(sys.argv[1]))["effects"]["cohesion"]
if sys.argv[2]:
    c["model"] = sys.argv[2]
print(json.dumps(c, separators=(",", ":")))
PY
)"
end="$("$PY" -c 'import json,sys; print(repr(int(sys.argv[1]) * json.load(open(sys.argv[2]))["time"]["dt"]))' "$NSTEPS" "$STATE")"
wet_args=(--set "effects.cohesion=$cohesion")
[[ -n "${PLUGIN_PATH:-}" ]] && wet_args+=(--allow-scene-plugins --set "plugins.search_paths=[\"$(cd "$PLUGIN_PATH" && pwd)\"]")

run() {  # run NAME [args...]
  local name="$1" pin=()
  shift
  [[ "$THREADS" == 1 ]] && command -v taskset >/dev/null && pin=(taskset -c "${CORE:-1}")
  rm -rf "$BENCH_DIR/wet_runs/$name"
  "${pin[@]}" "$WETBED" run "$STATE" --out "$BENCH_DIR/wet_runs/$name" --threads "$THREADS" --quiet \
    --set "time.end=$end" "$@" >"$BENCH_DIR/wet_runs/$name.stdout" 2>&1 ||
    { cat "$BENCH_DIR/wet_runs/$name.stdout" >&2; die "run $name failed"; }
}
for rep in $(seq 1 "$NREP"); do
  echo "rep $rep/$NREP"
  run "dry_r$rep"
  run "wet_r$rep" "${wet_args[@]}"
done

"$PY" - "$BENCH_DIR/wet_runs" "$RESULTS_DIR/wet_bench.md" "$NREP" "$NSTEPS" "$THREADS" "$cohesion" <<'PY'
import json, os, statistics, sys
runs, out, nrep, nsteps, threads, cohesion = sys.argv[1:7]
nrep = int(nrep)
S = {k: [json.load(open(os.path.join(runs, f"{k}_r{r}", "summary.json"))) for r in range(1, nrep + 1)]
     for k in ("dry", "wet")}
rate = {k: [s["particle_steps_per_second"] for s in v] for k, v in S.items()}
med = {k: statistics.median(v) for k, v in rate.items()}
pick = {k: S[k][rate[k].index(sorted(rate[k])[len(rate[k]) // 2])] for k in S}  # the median run
ratio = med["dry"] / med["wet"]
pair_ratios = [d / w for d, w in zip(rate["dry"], rate["wet"])]
L = [f"# Wet vs dry settled bed ({nsteps} steps, {threads} thread(s), {nrep} interleaved repetitions)", "",
     f"cohesion: `{cohesion}`", "",
     "| run | M particle-steps/s, median [min-max] | neighbour pairs | bridges |", "|---|---|---|---|"]
for k in ("dry", "wet"):
    v = rate[k]
    lq = pick[k].get("liquid", {})
    nb = lq.get("bridges_particle_particle", 0) + lq.get("bridges_particle_wall", 0) if lq else "-"
    L.append(f"| {k} | {med[k]/1e6:.3f} [{min(v)/1e6:.3f}-{max(v)/1e6:.3f}] | {pick[k]['neighbour_pairs']} | {nb} |")
L += ["", f"**Cost per particle-step, wet / dry: {ratio:.3f}** (ratio of the medians; per repetition: "
      + ", ".join(f"{x:.3f}" for x in pair_ratios) + ")", "",
      "Per-stage time of the median runs, ns per particle-step (stage seconds / (particles x steps)):", "",
      "| stage | dry | wet | wet - dry |", "|---|---|---|---|"]
ps = {k: pick[k]["particles"] * pick[k]["steps"] for k in S}
names = sorted(set(pick["dry"]["stages"]) | set(pick["wet"]["stages"]))
tot = {"dry": 0.0, "wet": 0.0}
for n in names:
    v = {k: pick[k]["stages"].get(n, {}).get("seconds", 0.0) / ps[k] * 1e9 for k in S}
    for k in S: tot[k] += v[k]
    L.append(f"| {n} | {v['dry']:.1f} | {v['wet']:.1f} | {v['wet'] - v['dry']:+.1f} |")
L.append(f"| total | {tot['dry']:.1f} | {tot['wet']:.1f} | {tot['wet'] - tot['dry']:+.1f} |")
open(out, "w").write("\n".join(L) + "\n")
print("\n".join(L))
PY
