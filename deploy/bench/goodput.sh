#!/usr/bin/env bash
# Goodput at 1, 3 and 6 hops with XBee-PRO S1 settings (the scenario defaults: 5" pipe, 9.14 m
# joints, 115 200 baud UART, MAC ACKs on; --fixed-routes, the 802.15.4 firmware's fixed DH/DL)
# and a saturating synthetic source: over DDS, and in the virtual air over SEEDS seeds (the
# model's spread, which a DDS run must fall inside) (BENCHMARKS.md, "Goodput").
#   deploy/bench/goodput.sh [HOPS...]        default: 1 3 6
# Env: DURATION (model s, default 5), RATE_HZ (1000: 352 kb/s offered, above the 250 kb/s PHY),
#      SPACING_M (9.14: every station hears every other), DDS (cyclonedds), TIME_SCALE (0.1:
#      DDS delay up to 1.9 ms of wall time stays inside the 192 us lookahead), SEEDS (30),
#      ROUTES (fixed | around).
source "$(dirname "$0")/lib.sh"
bench_enter_netns "$0" "$@"
DURATION="${DURATION:-5}"; RATE_HZ="${RATE_HZ:-1000}"; SPACING_M="${SPACING_M:-9.14}"
DDS="${DDS:-cyclonedds}"; TIME_SCALE="${TIME_SCALE:-0.1}"; SEEDS="${SEEDS:-30}"
ROUTES="${ROUTES:-fixed}"
route_flag=(); [[ "${ROUTES}" == fixed ]] && route_flag=(--fixed-routes)
bench_machine
for h in "${@:-1 3 6}"; do
  for hops in $h; do
    args=(--stations $((hops + 1)) --spacing-m "${SPACING_M}" --source synthetic
          --rate-hz "${RATE_HZ}" --duration "${DURATION}" "${route_flag[@]}")
    name="goodput-${hops}hop-${RATE_HZ}hz-${ROUTES}-${DDS}-ts${TIME_SCALE}"
    echo "\$ for seed in 1..${SEEDS}: ridanet up --air virtual ${args[*]} --seed \$seed"
    vdir="${BENCH_OUT}/${name}-virtual"; rm -rf "${vdir}"; mkdir -p "${vdir}"
    for seed in $(seq 1 "${SEEDS}"); do
      "${RIDANET_BIN}/ridanet" up --air virtual "${args[@]}" --seed "${seed}" --quiet \
        --summary "${vdir}/${seed}.json" --run-dir "${vdir}/run" > /dev/null 2>&1 ||
        echo "# virtual seed ${seed} failed"
    done
    python3 - "${vdir}" <<'PY'
import glob, json, statistics, sys
g = sorted(json.load(open(f))["goodput_bps"] / 1e3 for f in glob.glob(sys.argv[1] + "/*.json"))
if g:
    print(f"  virtual air over {len(g)} seeds: goodput min {g[0]:.1f} / median "
          f"{statistics.median(g):.1f} / max {g[-1]:.1f} kb/s")
PY
    bench_up_sampled "${name}" "${args[@]}" --dds "${DDS}" --time-scale "${TIME_SCALE}"
    bench_report "${name}"
  done
done
