#!/usr/bin/env bash
# Startup-to-all-matched time, RSS and CPU per station, and whether the string keeps real time,
# for strings of increasing length (BENCHMARKS.md, "Scale").
#   deploy/bench/scale.sh [N...]            default: 10 100 400
# Env: DURATION (model s, default 20), RATE_HZ (5), SPACING_M (30), SPP (stations per process,
#      0 = ridanet up's automatic choice), DDS (cyclonedds), MATCH_TIMEOUT (s, 0 = up's default
#      30 s + 0.2 s per station), PARTICIPANT (station: one DDS participant per station, the
#      default; process: the stations of a relay process share one), RIDANET_BIN, BENCH_OUT.
source "$(dirname "$0")/lib.sh"
bench_enter_netns "$0" "$@"
DURATION="${DURATION:-20}"; RATE_HZ="${RATE_HZ:-5}"; SPACING_M="${SPACING_M:-30}"
SPP="${SPP:-0}"; DDS="${DDS:-cyclonedds}"; MATCH_TIMEOUT="${MATCH_TIMEOUT:-0}"
PARTICIPANT="${PARTICIPANT:-station}"
bench_machine
for n in "${@:-10 100 400}"; do
  for m in $n; do
    name="scale-${m}-spp${SPP}-${DDS}-mt${MATCH_TIMEOUT}-pp${PARTICIPANT}"
    bench_up_sampled "${name}" --stations "${m}" --spacing-m "${SPACING_M}" --source synthetic \
      --rate-hz "${RATE_HZ}" --dds "${DDS}" --duration "${DURATION}" --stations-per-process "${SPP}" \
      --match-timeout-s "${MATCH_TIMEOUT}" --participant "${PARTICIPANT}"
    bench_report "${name}"
    # What the stations logged: payloads dropped (by reason), route changes, DDS liveliness.
    cat "${BENCH_OUT}/${name}"/logs/*.log 2>/dev/null | awk '
      /dropped a payload/ { drops[$NF]++ }
      /route change/ { routes++ }
      /\(DDS liveliness[;)]/ { if ($0 ~ /not alive/) lost++; else back++ }
      /DDS reports neighbour .* not alive, but/ { overruled++ }
      END {
        d = ""; for (r in drops) d = d " " r " " drops[r]
        printf "  stations logged: drops%s; route changes %d; neighbours not alive %d, alive again %d; losses overruled while samples came %d\n",
               (d == "" ? " 0" : d), routes, lost, back, overruled }'
  done
done
