#!/usr/bin/env bash
# The whole system at 5 Hz over 10 hops (the main job's string: 11 radios in 5" pipe, a relay
# every 3 joints) with capsule, motor and navigator, one 120 s connection stop with R-IDA, on
# each vendor given (default: cyclonedds fastdds mixed). Prints, per run: CPU and RSS per
# process, the navigator's cost per sample, the age of nav_state (capsule sample time ->
# navigator publish, model time), what verify says against the capsule's log, and the
# navigation result. Usage: deploy/bench/whole_system.sh [VENDOR...]
# Env: UP_ARGS (more `ridanet up` options, e.g. "--pace-step-ms 0"), RIDANET_BIN, BENCH_OUT.
set -euo pipefail
source "$(dirname "$0")/lib.sh"
bench_enter_netns "$0" "$@"
bench_machine
vendors=("$@")
[ ${#vendors[@]} -gt 0 ] || vendors=(cyclonedds fastdds mixed)
repo="$(cd "$(dirname "$0")/../.." && pwd)"
read -ra extra <<< "${UP_ARGS:-}"  # more `ridanet up` options, e.g. UP_ARGS="--pace-step-ms 0"
for v in "${vendors[@]}"; do
  out="${BENCH_OUT}/whole-${v}"
  rm -rf "$out"
  mkdir -p "$out"
  cmd=("${RIDANET_BIN}/ridanet" up --scenario "${repo}/deploy/scenarios/drill-pipe-5in.toml"
       --source capsule --dds "$v" --duration 120 --run-dir "$out/run" --summary "$out/summary.json" --quiet
       "${extra[@]}")
  echo "# load before: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "\$ ${cmd[*]}"
  "${cmd[@]}" 2> "$out/up.log" || { echo "ridanet up failed: see $out/up.log"; tail -5 "$out/up.log"; continue; }
  echo "# load after: $(cut -d' ' -f1-3 /proc/loadavg)"
  python3 - "$out/summary.json" "$out/run/navigator.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); n = json.load(open(sys.argv[2]))
print(f"{s['run']['dds']}: {s['run']['stations']} stations, {s['run']['duration_s']:.1f} s model, "
      f"all matched after {s['run']['startup_to_all_matched_s']:.2f} s")
print("  process            cpu % of a core   RSS MB")
for p in s["process_usage"]:
    print(f"  {p['name']:<18} {p['cpu_pct_of_core']:8.2f}        {p['rss_mb']:7.1f}")
tot = sum(p['cpu_pct_of_core'] for p in s["process_usage"])
print(f"  total              {tot:8.2f}        {sum(p['rss_mb'] for p in s['process_usage']):7.1f}")
c, a = n["cost_per_sample_us"], n["nav_state_age_ms"]
print(f"  navigator cost per sample: p50 {c['p50']:.1f} us, p99 {c['p99']:.1f} us, max {c['max']:.1f} us ({c['count']} samples)")
print(f"  nav_state age (sample -> publish): p50 {a['p50']:.1f} ms, p99 {a['p99']:.1f} ms, max {a['max']:.1f} ms ({a['count']} states)")
v = s["verify"]
print(f"  verify: capsule {v['capsule_samples']}, surface {v['surface_samples']}, matched {v['matched']}, "
      f"mismatched {v['mismatched']}, missing {v['missing']}, backfilled {v['backfilled']}, duplicates {v['duplicates']}")
nv, m = s["nav"], s["motor"]
print(f"  nav: stops {nv['stops']}, nav_state {nv['nav_state_samples']}, deadline missed {nv['deadline_missed']}, "
      f"final azimuth {nv['final_azimuth_deg']:.3f} ± {nv['final_azimuth_sigma_deg']:.3f}° (error {nv['final_azimuth_error_deg']:.3f}°); "
      f"motor accepted {m['accepted']}, rejected {m['rejected_auth']}/{m['rejected_replay']}/{m['rejected_range']}")
print(f"  stream: latency p50 {s['latency_ms']['p50']:.1f} ms p99 {s['latency_ms']['p99']:.1f} ms; "
      f"fidelity: {s['fidelity']['frames_late_decisive']} of {s['fidelity']['frames_heard']} frames late-decisive; retries {s['retries']}")
PY
done
