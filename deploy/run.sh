#!/usr/bin/env bash
# The main job: install what is missing, build, and run the whole system on the default virtual
# drill string — capsule and motor at the BHA, 11 XBee-PRO S1 radios in 5" drill pipe (a relay
# every 3 joints), the surface navigator — for one 120 s connection stop (alignment, a signed
# R-IDA rotation, a survey), with its live view. Extra arguments go to `ridanet up` (e.g.
# --dds mixed --duration 300 --monitor 127.0.0.1:8080). The run folder (scenario, logs, the
# capsule's and the surface's sample logs, summary.json) is written under runs/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
bash deploy/build.sh
args=(up --scenario deploy/scenarios/drill-pipe-5in.toml --source capsule --duration 120 "$@")
# DDS stays on loopback by the bus' own configuration; as root we also fence the run into a
# private network namespace, as every demo here does.
if [ "$(id -u)" -eq 0 ]; then
  exec unshare -n -- sh -c 'ip link set lo up; exec build/bin/ridanet "$@"' sh "${args[@]}"
fi
exec build/bin/ridanet "${args[@]}"
