#!/usr/bin/env bash
# The DDS air against the virtual air, same scenario and seed (conservative synchronisation,
# docs/station.md): equality of sent/delivered/missing/retries/latency, promise traffic, wall
# time and CPU (BENCHMARKS.md, "Exact air").
#   deploy/bench/exact_air.sh main          the main job's string (drill-pipe-5in: 11 radios), synthetic 5 Hz, 20 model s,
#                                           on cyclonedds, fastdds, mixed at pace real and max
#   deploy/bench/exact_air.sh goodput       saturated 1, 3, 6 hops at pace max (cyclonedds)
#   deploy/bench/exact_air.sh scale         100 stations, 60 model s at pace max, shared
#                                           participants (cyclonedds)
#   deploy/bench/exact_air.sh scale-real    100 stations, one participant each, 20 model s at
#                                           pace real in steps of 0, 100 and 500 ms (cyclonedds)
source "$(dirname "$0")/lib.sh"
bench_enter_netns "$0" "$@"
bench_machine
compare() {  # compare NAME VIRTUAL.json DDS.json
  python3 - "$@" <<'PY'
import json, sys
name, v, d = sys.argv[1], json.load(open(sys.argv[2])), json.load(open(sys.argv[3]))
keys = ["sent", "delivered", "missing", "in_flight"]
same = all(v[k] == d[k] for k in keys)
rv = sum(s["retries"] for s in v["stations"]); rd = sum(s["retries"] for s in d["stations"])
lat = (v["latency_ms"]["p50"], v["latency_ms"]["p99"]), (d["latency_ms"]["p50"], d["latency_ms"]["p99"])
f = d["fidelity"]; run = d["run"]; n = run["stations"]; wall = run.get("wall_s", 0) or 1
cpu = sum(p["cpu_s"] for p in d.get("process_usage", []))
print(f"{name}: {'EQUAL' if same and rv == rd and lat[0] == lat[1] else 'DIFFERENT'}: "
      f"sent {d['sent']}/{v['sent']} delivered {d['delivered']}/{v['delivered']} missing "
      f"{d['missing']}/{v['missing']} retries {rd}/{rv} latency p50/p99 {lat[1][0]:.2f}/{lat[1][1]:.2f}"
      f" vs {lat[0][0]:.2f}/{lat[0][1]:.2f} ms (dds/virtual)")
print(f"  air frames {f['air_frames_sent']}, promise messages {f['promises_sent']} "
      f"({f['promises_per_frame']:.2f} per frame, {f['promises_sent']/n/run['duration_s']:.1f} per "
      f"station per model s); late {f['frames_late']}, violations {f['promise_violations']}; "
      f"wall {wall:.1f} s for {run['duration_s']:.0f} model s; max lag {run['max_lag_s']:.3f} s; "
      f"CPU {cpu:.1f} s ({100*cpu/wall:.0f} % of a core, {100*cpu/wall/n:.1f} % per station)")
PY
}
run_pair() {  # run_pair NAME DDS PACE ARGS...
  local name="$1" dds="$2" pace="$3"; shift 3
  local dir="${BENCH_OUT}/${name}"; rm -rf "${dir}" "${dir}-v"; mkdir -p "${BENCH_OUT}"
  echo "\$ ridanet up --air virtual $*  /  ridanet up --dds ${dds} --pace ${pace} $*"
  "${RIDANET_BIN}/ridanet" up --air virtual "$@" --quiet --summary "${dir}-v.json" \
    --run-dir "${dir}-v" > /dev/null 2>&1 || echo "# virtual run failed"
  "${RIDANET_BIN}/ridanet" up --dds "${dds}" --pace "${pace}" "$@" --quiet \
    --summary "${dir}.json" --run-dir "${dir}" > "${dir}.out" 2>&1 || echo "# dds run exit $?"
  echo "# load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
  compare "${name}" "${dir}-v.json" "${dir}.json"
}
case "${1:-main}" in
  main)
    for dds in cyclonedds fastdds mixed; do
      for pace in real max; do
        run_pair "exact-main-${dds}-${pace}" "${dds}" "${pace}" \
          --scenario "$(dirname "$0")/../scenarios/drill-pipe-5in.toml" --source synthetic --duration 20
      done
    done ;;
  goodput)
    for hops in 1 3 6; do
      run_pair "exact-goodput-${hops}hop" cyclonedds max --stations $((hops + 1)) \
        --spacing-m 9.14 --source synthetic --rate-hz 1000 --fixed-routes --duration 5
    done ;;
  scale)
    run_pair "exact-100-max" cyclonedds max --stations 100 --spacing-m 30 --source synthetic \
      --duration 60 --participant process ;;
  scale-real)
    for step in ${PACE_STEPS_MS:-0 100 500}; do
      run_pair "exact-100-real-step${step}" cyclonedds real --pace-step-ms "${step}" \
        --stations 100 --spacing-m 30 --source synthetic --duration 20 --participant station
    done ;;
esac
