#!/usr/bin/env bash
# Digi's throughput test (100 000 bytes at 115 200 baud) at 1, 3 and 6 hops, in the virtual air
# and over a DDS string (`ridanet throughput --dds`), the two side by side; they must agree
# run for run (docs/throughput.md, "Over DDS"). Too long for ctest: 1429 packets a seed.
#   deploy/bench/throughput.sh [HOPS...]        default: 1 3 6
# Env: FIRMWARE (digimesh | 802.15.4, default digimesh), DDS (cyclonedds), SEEDS (3),
#      BYTES (100000), EXTRA (more ridanet throughput flags, e.g. --host-waits-tx-status).
source "$(dirname "$0")/lib.sh"
bench_enter_netns "$0" "$@"
FIRMWARE="${FIRMWARE:-digimesh}"; DDS="${DDS:-cyclonedds}"; SEEDS="${SEEDS:-3}"
BYTES="${BYTES:-100000}"; EXTRA="${EXTRA:-}"
bench_machine
for hops in ${@:-1 3 6}; do
  args=(--firmware "${FIRMWARE}" --hops "${hops}" --bytes "${BYTES}" --baud 115200
        --seeds "${SEEDS}" ${EXTRA})
  echo "\$ ridanet throughput ${args[*]}   /   ... --dds ${DDS}"
  work="${BENCH_OUT}/throughput-${FIRMWARE}-${hops}hop-${DDS}"
  rm -rf "${work}"; mkdir -p "${work}"
  "${RIDANET_BIN}/ridanet" throughput "${args[@]}" --json > "${work}/virtual.json"
  t0=$(date +%s.%N)
  "${RIDANET_BIN}/ridanet" throughput "${args[@]}" --dds "${DDS}" --work-dir "${work}/dds" \
    --json > "${work}/dds.json"
  t1=$(date +%s.%N)
  python3 - "${work}" "$(echo "${t1} - ${t0}" | bc)" <<'PY'
import json, sys
v = json.load(open(sys.argv[1] + "/virtual.json"))
d = json.load(open(sys.argv[1] + "/dds.json"))
same = all(a["goodput_bps"] == b["goodput_bps"] and a["elapsed_s"] == b["elapsed_s"]
           for a, b in zip(v["runs"], d["runs"]))
print(f"  virtual {v['goodput_bps']/1e3:.2f} kb/s ({v['goodput_min_bps']/1e3:.2f}-"
      f"{v['goodput_max_bps']/1e3:.2f}), dds {d['goodput_bps']/1e3:.2f} kb/s "
      f"({d['goodput_min_bps']/1e3:.2f}-{d['goodput_max_bps']/1e3:.2f}), "
      f"run for run {'equal' if same else 'DIFFERENT'}; dds wall {float(sys.argv[2]):.1f} s")
PY
done
