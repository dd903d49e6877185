#!/usr/bin/env bash
# deploy/bench/faults.sh [VENDOR...] — the fault campaign (issue 14 part 4, BENCHMARKS.md
# section 10): the whole system (`ridanet up --source capsule`) under
#   storm        SIGKILL of a random middle relay every 2 s for 60 s, each started again at once
#   freeze S     SIGSTOP of relay 3 for S s (1 s lease: 3 s and 12 s, past the 5 s backfill delay)
#   starve P     relay 3 held to P % of one core (cgroup v1 cpu.cfs_quota_us) for 30 s
#   capsule      SIGKILL of the capsule during the R-IDA rotation, started again at once
#   net K V      the string across three hosts (tests/support/hosts_sandbox.sh 3), on both
#                directions of host h1's link for 30 s: loss V %, a V kbit/s link, reordering
#                of V % of the packets
# and prints, per case, detection, reroute and rejoin times, `ridanet verify` (missing =
# samples of the capsule's log the surface never delivered, duplicates, backfilled) and the
# summary's fidelity. VENDOR: cyclonedds (default), fastdds, mixed. FAULTS_CASES="storm freeze:3"
# runs a subset. Raw files in $BENCH_OUT/faults-*. Runs as root (namespaces, cgroups, tc).
#
# This kernel (6.18, Firecracker) has no netem qdisc and no gact/police actions, so:
#   - loss is real kernel loss: a classic-BPF classifier (`ld rand`) puts a random share of the
#     packets into an htb class whose pfifo has limit 0;
#   - there is no fixed added latency: `rate` makes h1's link narrow (htb, smallest burst), so
#     packets wait for their serialisation and behind each other (delay that grows with load,
#     and tail drops once the queue is full);
#   - reordering is real: a random share of the packets goes through a narrow class while the
#     rest go straight on, so the held ones are overtaken.
source "$(dirname "$0")/lib.sh"
here="$(cd "$(dirname "$0")" && pwd)"
repo="$(cd "${here}/../.." && pwd)"
vendors=("$@")
[[ ${#vendors[@]} -gt 0 ]] || vendors=(cyclonedds)
cases=(${FAULTS_CASES:-storm freeze:3 freeze:12 starve:2 starve:0.5 capsule net:loss:5 net:loss:20 net:rate:2000 net:reorder:20})
mkdir -p "${BENCH_OUT}"
bench_machine
echo "# cgroups: $(stat -fc %T /sys/fs/cgroup) at /sys/fs/cgroup; cpu controller: $(ls -d /sys/fs/cgroup/cpu 2>/dev/null || echo none)"
echo "# tc qdisc netem (probed in a scratch namespace): $(unshare -n sh -c 'tc qdisc add dev lo root netem 2>/dev/null && echo present || echo absent')"

in_netns() { unshare -n bash -c 'ip link set lo up && exec "$@"' _ "$@"; }

for vendor in "${vendors[@]}"; do
  for c in "${cases[@]}"; do
    IFS=: read -r kind a1 a2 <<<"${c}"
    name="faults-${vendor}-${kind}${a1:+-${a1}}${a2:+-${a2}}"
    common=(--bin "${RIDANET_BIN}" --run-dir "${BENCH_OUT}/${name}" --dds "${vendor}")
    rm -rf "${BENCH_OUT:?}/${name}"
    echo
    echo "## ${name}  (load average $(cut -d' ' -f1-3 /proc/loadavg), $(date -u +%T) UTC)"
    case "${kind}" in
      storm)
        in_netns python3 "${here}/faults.py" storm "${common[@]}" --duration 100 || true ;;
      freeze|starve)
        in_netns python3 "${here}/faults.py" "${kind}" "${a1}" "${common[@]}" --duration 60 || true ;;
      capsule)
        in_netns python3 "${here}/faults.py" capsule "${common[@]}" --duration 100 || true ;;
      net)
        "${repo}/tests/support/hosts_sandbox.sh" 3 python3 "${here}/faults.py" net "${a1}" "${a2}" \
          "${common[@]}" --hosts "${repo}/deploy/hosts/three-hosts.toml" --duration 60 || true ;;
      *) echo "faults.sh: unknown case '${c}' (storm, freeze:S, starve:P, capsule, net:KIND:V)" >&2
         exit 2 ;;
    esac
  done
done

echo
echo "## table (missing samples among the last two logged are in flight at the stop, not unaccounted)"
python3 "${here}/faults.py" table "${BENCH_OUT}"/faults-*.faults.json
