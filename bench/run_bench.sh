#!/usr/bin/env bash
# bench/run_bench.sh -- whole-scene throughput of wetbed on the reference bed, against
# LIGGGHTS and LAMMPS on the same bed (../shared/bench/peers) when they are installed.
#
#   bash bench/run_bench.sh [prep|time|all]          (default: all = prep, then time)
#
# prep: the two states, prepared once and cached in $BENCH_DIR (skipped when the cache
#       matches the scenes and settings; delete $BENCH_DIR to redo it with a new build):
#         settled  -- configs/bench/settled_bed.json run to its end (SETTLE_END), its final
#                     `vtk` snapshot turned into a list-insertion scene by
#                     tools/state_to_scene.py
#         agitated -- the settled state with Gaussian velocities (sigma 0.3 m/s per
#                     component, fixed seed) in configs/bench/agitated_bed.json (spout body
#                     force), run AGITATE_STEPS warm-up steps, final snapshot converted again
#       and, with the peers, `run_peers.sh prep` (their own settle + agitate, untimed).
# time: NREP repetitions, interleaved (rep 1 of every case, then rep 2, ...): wetbed on both
#       states with --threads 1 (pinned to one core like the peers' single rank) and
#       --threads 2, then `run_peers.sh time` with NREP=1 (both codes, both states, 1 and 2
#       MPI ranks) and its `report`. particle-steps/s: wetbed's summary.json
#       particle_steps_per_second; the peers' atoms x steps / Loop time. Medians over the
#       repetitions go to bench/results/bench.md (+ bench.json) with the ratios wetbed/peer
#       at the same number of cores.
#
# Environment:
#   NSTEPS        timed steps per run (10000 = 0.2 s at dt = 2e-5 s; the peers get the same)
#   NREP          repetitions (3)
#   THREADS       wetbed thread counts to time ("1 2")
#   SETTLE_END    simulated settling time in s (default: time.end of settled_bed.json)
#   AGITATE_STEPS warm-up steps of the agitated state (15000, as the peer decks)
#   PEERS         auto (default: when liggghts, lmp and mpirun are installed) | 0 | 1
#   PEER_DECKS    the peer decks (default ../shared/bench/peers next to the repository)
#   BENCH_DIR     cache and run folders (default /tmp/wetbed_bench)
#   RESULTS_DIR   where the tables go (default bench/results)
#   WETBED        the wetbed executable (default build/bin/wetbed)
#   PREP_THREADS  threads of the untimed preparation runs (1)
#   STATE         common (default when the peers run): wetbed times the very states the
#                 peers time, the LIGGGHTS-prepared data files converted by
#                 tools/lammps_data_to_scene.py (no pair history in either code at the
#                 start); own: wetbed's own settled/agitated states (prep_wetbed)
#   NWARM         the peers' untimed steps before each timed run (500; read by run_peers.sh)
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
PY=/usr/bin/python3
WETBED="${WETBED:-$ROOT/build/bin/wetbed}"
NSTEPS="${NSTEPS:-10000}"
NREP="${NREP:-3}"
THREADS="${THREADS:-1 2}"
AGITATE_STEPS="${AGITATE_STEPS:-15000}"
PEERS="${PEERS:-auto}"
STATE="${STATE:-}"
PEER_DECKS="${PEER_DECKS:-$(cd "$ROOT/.." && pwd)/shared/bench/peers}"
BENCH_DIR="${BENCH_DIR:-/tmp/wetbed_bench}"
RESULTS_DIR="${RESULTS_DIR:-$ROOT/bench/results}"
SETTLED_SCENE="$ROOT/configs/bench/settled_bed.json"
AGITATED_SCENE="$ROOT/configs/bench/agitated_bed.json"
SIGMA=0.3           # m/s, as lig_agitate.in / lmp_agitate.in
SEED=15485863       # the peer decks' seed of the x component

die() {
  echo "run_bench.sh: ERROR: $*" >&2
  exit 1
}
say() { printf '\n== %s ==\n' "$*"; }

[[ -x "$WETBED" ]] || die "$WETBED not found: build first (bash tools/setup.sh test, or cmake --build build)"
[[ -x "$PY" ]] || die "$PY not found (the harness needs Debian's python3 with numpy)"
[[ "$NSTEPS" =~ ^[1-9][0-9]*$ ]] || die "NSTEPS must be a positive integer, got '$NSTEPS'"
[[ "$NREP" =~ ^[1-9][0-9]*$ ]] || die "NREP must be a positive integer, got '$NREP'"
[[ "$AGITATE_STEPS" =~ ^[1-9][0-9]*$ ]] || die "AGITATE_STEPS must be a positive integer"
mkdir -p "$BENCH_DIR/runs" "$RESULTS_DIR"

# json_get FILE EXPR: a value from a JSON file (EXPR indexes `d`, e.g. 'd["time"]["dt"]')
json_get() { "$PY" -c 'import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))' "$1" "$2"; }
DT="$(json_get "$SETTLED_SCENE" 'd["time"]["dt"]')"
SETTLE_END="${SETTLE_END:-$(json_get "$SETTLED_SCENE" 'd["time"]["end"]')}"
# steps -> simulated end time, printed exactly (repr of the double)
end_of() { "$PY" -c 'import sys; print(repr(int(sys.argv[1]) * float(sys.argv[2])))' "$1" "$DT"; }
sha() { sha256sum "$@" | sha256sum | cut -c1-16; }

have_peers() {
  case "$PEERS" in
    0) return 1 ;;
    1) return 0 ;;
    auto) command -v liggghts >/dev/null && command -v lmp >/dev/null && command -v mpirun >/dev/null &&
      [[ -x "$PEER_DECKS/run_peers.sh" || -r "$PEER_DECKS/run_peers.sh" ]] ;;
    *) die "PEERS must be auto, 0 or 1, got '$PEERS'" ;;
  esac
}
peers() {
  RUN_DIR="$BENCH_DIR/peers" RES_DIR="${PEER_RES:-$BENCH_DIR/peers_results}" \
    NREP="${PEER_NREP:-1}" NSTEPS_SETTLED="$NSTEPS" NSTEPS_AGITATED="$NSTEPS" \
    bash "$PEER_DECKS/run_peers.sh" "$@"
}

# wetbed_run NAME SCENE THREADS [wetbed args...]: one run into $BENCH_DIR/runs/NAME
wetbed_run() {
  local name="$1" scene="$2" threads="$3"
  shift 3
  local out="$BENCH_DIR/runs/$name" pin=()
  [[ "$threads" == 1 ]] && command -v taskset >/dev/null && pin=(taskset -c "${CORE:-1}")
  rm -rf "$out"
  if ! "${pin[@]}" "$WETBED" run "$scene" --out "$out" \
    --threads "$threads" --quiet "$@" >"$BENCH_DIR/runs/$name.stdout" 2>&1; then
    cat "$BENCH_DIR/runs/$name.stdout" >&2
    die "wetbed run $name failed (see $out/wetbed.log)"
  fi
  printf '%-34s %s\n' "$name" "$(json_get "$out/summary.json" \
    '"%d particles x %d steps, %.1f s wall, %.3f M particle-steps/s" % (d["particles"], d["steps"], d["wall_seconds"], d["particle_steps_per_second"] / 1e6)')"
}

prep_wetbed() {
  local vtk='effects.analysis=[{"model":"vtk","every":1e9}]'  # t = 0 and the final state
  local stamp_s stamp_a
  stamp_s="settle_end=$SETTLE_END $(sha "$SETTLED_SCENE")"
  if [[ -f "$BENCH_DIR/settled_state.json" && "$(cat "$BENCH_DIR/settled_state.stamp" 2>/dev/null)" == "$stamp_s" ]]; then
    echo "settled state: cached ($BENCH_DIR/settled_state.json)"
  else
    say "wetbed prep: settling configs/bench/settled_bed.json for $SETTLE_END s (untimed)"
    wetbed_run prep_settle "$SETTLED_SCENE" "${PREP_THREADS:-1}" --set "time.end=$SETTLE_END" --set "$vtk"
    "$PY" tools/state_to_scene.py "$BENCH_DIR/runs/prep_settle" "$SETTLED_SCENE" "$BENCH_DIR/settled_state.json"
    echo "$stamp_s" >"$BENCH_DIR/settled_state.stamp"
    rm -f "$BENCH_DIR/agitated_state.stamp"
  fi
  stamp_a="$stamp_s agitate=$AGITATE_STEPS sigma=$SIGMA seed=$SEED $(sha "$AGITATED_SCENE")"
  if [[ -f "$BENCH_DIR/agitated_state.json" && "$(cat "$BENCH_DIR/agitated_state.stamp" 2>/dev/null)" == "$stamp_a" ]]; then
    echo "agitated state: cached ($BENCH_DIR/agitated_state.json)"
  else
    say "wetbed prep: agitating the settled bed for $AGITATE_STEPS steps (untimed)"
    "$PY" tools/state_to_scene.py "$BENCH_DIR/runs/prep_settle" "$AGITATED_SCENE" "$BENCH_DIR/agitate_start.json" \
      --gaussian-velocity "$SIGMA" --seed "$SEED"
    wetbed_run prep_agitate "$BENCH_DIR/agitate_start.json" "${PREP_THREADS:-1}" \
      --set "time.end=$(end_of "$AGITATE_STEPS")" --set "$vtk"
    "$PY" tools/state_to_scene.py "$BENCH_DIR/runs/prep_agitate" "$AGITATED_SCENE" "$BENCH_DIR/agitated_state.json"
    echo "$stamp_a" >"$BENCH_DIR/agitated_state.stamp"
  fi
}

prep_peers() {
  if ! have_peers; then
    echo "peers: liggghts/lmp/mpirun or $PEER_DECKS/run_peers.sh not found: wetbed only"
    return
  fi
  if [[ -f "$BENCH_DIR/peers/lig_settled.data" && -f "$BENCH_DIR/peers/lig_agitated.data" ]]; then
    echo "peer states: cached ($BENCH_DIR/peers/lig_{settled,agitated}.data)"
  else
    say "peers prep: run_peers.sh prep (LIGGGHTS and LAMMPS settle + agitate, untimed)"
    peers prep
  fi
}

timed() {
  [[ -f "$BENCH_DIR/settled_state.json" && -f "$BENCH_DIR/agitated_state.json" ]] ||
    die "no prepared states in $BENCH_DIR: run 'bash bench/run_bench.sh prep' first"
  local with_peers=0
  if have_peers; then
    [[ -f "$BENCH_DIR/peers/lig_settled.data" && -f "$BENCH_DIR/peers/lig_agitated.data" ]] ||
      die "no peer states in $BENCH_DIR/peers: run 'bash bench/run_bench.sh prep' first"
    with_peers=1
  fi
  local tag end rep st t
  tag="$(date +%Y%m%d-%H%M%S)"
  end="$(end_of "$NSTEPS")"
  rm -rf "$BENCH_DIR/timed"
  mkdir -p "$BENCH_DIR/timed"
  for rep in $(seq 1 "$NREP"); do
    say "rep $rep/$NREP: wetbed, $NSTEPS steps"
    for st in settled agitated; do
      for t in $THREADS; do
        wetbed_run "time_${st}_t${t}_r${rep}" "$BENCH_DIR/${st}_state.json" "$t" --set "time.end=$end"
        cp "$BENCH_DIR/runs/time_${st}_t${t}_r${rep}/summary.json" "$BENCH_DIR/timed/wetbed_${st}_t${t}_r${rep}.json"
      done
    done
    if [[ $with_peers == 1 ]]; then
      say "rep $rep/$NREP: peers (run_peers.sh time, NREP=1, $NSTEPS steps)"
      peers time
      PEER_RES="$BENCH_DIR/timed/peers_r$rep" peers report >/dev/null
    fi
  done
  say "report"
  "$PY" - "$BENCH_DIR/timed" "$RESULTS_DIR" "$tag" "$NSTEPS" "$NREP" "$(uname -n)" "$(nproc)" <<'PY'
import glob, json, os, re, statistics, sys
timed, res, tag, nsteps, nrep, host, ncpu = sys.argv[1:8]
runs = {}  # (code, state, cores) -> [particle-steps/s]
extra = {}
for f in sorted(glob.glob(os.path.join(timed, "wetbed_*_r*.json"))):
    st, t = re.match(r"wetbed_(\w+?)_t(\d+)_r\d+\.json", os.path.basename(f)).groups()
    d = json.load(open(f))
    runs.setdefault(("wetbed", st, int(t)), []).append(d["particle_steps_per_second"])
    nb = d.get("neighbour_builds")
    extra.setdefault(("wetbed", st, int(t)), []).append(nb)
for f in sorted(glob.glob(os.path.join(timed, "peers_r*", "results.json"))):
    for r in json.load(open(f)):
        if r["kind"] == "t" and r["model"] == "dry":
            runs.setdefault((r["code"], r["state"], r["np"]), []).append(r["psteps_per_s"])
            extra.setdefault((r["code"], r["state"], r["np"]), []).append(r.get("neigh_builds"))
med = {k: statistics.median(v) for k, v in runs.items()}
codes = [c for c in ("wetbed", "liggghts", "lammps") if any(k[0] == c for k in runs)]
states = [s for s in ("settled", "agitated") if any(k[1] == s for k in runs)]
cores = sorted({k[2] for k in runs})
fmt = lambda x: "-" if x is None else "%.3f" % (x / 1e6)
out = [f"# wetbed vs peers: particle-steps per second ({tag})", "",
       f"Machine {host}, {ncpu} CPUs. {nsteps} timed steps per run, median of {nrep} interleaved "
       "repetitions (min-max in brackets), in millions of particle-steps per second for the whole "
       "run (all cores together). wetbed: summary.json particle_steps_per_second, `--threads N` "
       "(1 thread pinned to one core); LIGGGHTS/LAMMPS: atoms x steps / Loop time, N MPI ranks, "
       "via ../shared/bench/peers/run_peers.sh. Ratios > 1: wetbed is faster.", "",
       "| state | cores | " + " | ".join(codes) + "".join(f" | wetbed / {c}" for c in codes if c != "wetbed") + " |",
       "|---|---|" + "---|" * (len(codes) + len([c for c in codes if c != "wetbed"]))]
for st in states:
    for n in cores:
        cells = []
        for c in codes:
            v = runs.get((c, st, n))
            cells.append("-" if not v else "%s [%s-%s]" % (fmt(med[(c, st, n)]), fmt(min(v)), fmt(max(v))))
        for c in codes:
            if c == "wetbed":
                continue
            a, b = med.get(("wetbed", st, n)), med.get((c, st, n))
            cells.append("-" if a is None or b is None else "%.2f" % (a / b))
        out.append(f"| {st} | {n} | " + " | ".join(cells) + " |")
out += ["", "Neighbour-list builds per run (median): " + ", ".join(
    "%s %s %d: %s" % (c, st, n, "-" if not [x for x in extra[(c, st, n)] if x is not None]
                      else int(statistics.median([x for x in extra[(c, st, n)] if x is not None])))
    for (c, st, n) in sorted(extra)), ""]
os.makedirs(res, exist_ok=True)
open(os.path.join(res, "bench.md"), "w").write("\n".join(out))
json.dump({"tag": tag, "host": host, "cpus": int(ncpu), "nsteps": int(nsteps), "nrep": int(nrep),
           "runs": [{"code": c, "state": s, "cores": n, "particle_steps_per_second": v,
                     "median": med[(c, s, n)]} for (c, s, n), v in sorted(runs.items())]},
          open(os.path.join(res, "bench.json"), "w"), indent=1)
print("\n".join(out))
print("written:", os.path.join(res, "bench.md"), os.path.join(res, "bench.json"))
PY
}

# The peers' LIGGGHTS-prepared states as wetbed scenes: all three codes time one state.
prep_common() {
  local st
  for st in settled agitated; do
    "$PY" tools/lammps_data_to_scene.py "$BENCH_DIR/peers/lig_$st.data" "$ROOT/configs/bench/${st}_bed.json" \
      "$BENCH_DIR/${st}_state.json"
  done
}

prep() {
  [[ -n "$STATE" ]] || { if have_peers; then STATE=common; else STATE=own; fi; }
  case "$STATE" in
    common) have_peers || die "STATE=common needs the peers (liggghts, lmp, mpirun)"
      prep_peers; prep_common ;;
    own) prep_wetbed; prep_peers ;;
    *) die "STATE must be common or own, got '$STATE'" ;;
  esac
}

case "${1:-all}" in
  prep) prep ;;
  time) timed ;;
  all) prep; timed ;;
  *) die "unknown stage '$1' (prep, time or all)" ;;
esac
