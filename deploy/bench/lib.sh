#!/usr/bin/env bash
# Shared helpers of the deploy/bench/*.sh scripts (sourced, not run).
#  - bench_enter_netns: re-run the calling script inside a private network namespace (only lo
#    up), so no DDS traffic can leave the machine and no other run on the machine is heard.
#  - bench_machine: the machine facts printed before every measurement.
#  - bench_up_sampled: `ridanet up` with a sampler of RSS/CPU of every process in processes.json.
#  - bench_report: one line per run from the summary JSON, the logs and the samples.
set -euo pipefail

# The binaries of the checkout this script belongs to, unless told otherwise.
RIDANET_BIN="${RIDANET_BIN:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)/build/bin}"
BENCH_OUT="${BENCH_OUT:-/tmp/ridanet-bench}"

bench_enter_netns() {
  if [[ "${RIDANET_BENCH_IN_NETNS:-}" != 1 ]]; then
    exec env RIDANET_BENCH_IN_NETNS=1 unshare -n bash -c 'ip link set lo up && exec "$@"' _ "$@"
  fi
}

bench_machine() {
  echo "# machine: $(uname -srm), nproc $(nproc), $(awk '/MemTotal/{printf "RAM %.1f GiB", $2/1048576}' /proc/meminfo)"
  echo "# cpu: $(awk -F': ' '/model name/{print $2; exit}' /proc/cpuinfo)"
  echo "# load average now: $(cut -d' ' -f1-3 /proc/loadavg)  ($(date -u +%FT%TZ))"
  echo "# binaries: ${RIDANET_BIN} (git $(git -C "$(dirname "$0")/../.." rev-parse --short HEAD 2>/dev/null || echo '?'))"
}

# Samples every process of a run folder every 0.5 s: t, pid, utime+stime ticks, VmRSS kB, load1.
BENCH_SAMPLER_PY=$(cat <<'PY'
import json, os, sys, time
run_dir, launcher, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
pj = os.path.join(run_dir, "processes.json")
with open(out, "w") as f:
    f.write("t_s,pid,cpu_ticks,rss_kb,load1\n")
    t0 = time.monotonic()
    pids = []
    while True:
        try:
            os.kill(launcher, 0)
        except ProcessLookupError:
            break
        if not pids and os.path.exists(pj):
            try:
                pids = [p["pid"] for p in json.load(open(pj))["processes"]]
            except Exception:
                pids = []
        load1 = open("/proc/loadavg").read().split()[0]
        t = time.monotonic() - t0
        for pid in pids:
            try:
                st = open(f"/proc/{pid}/stat").read()
                fields = st[st.rindex(")") + 2:].split()
                ticks = int(fields[11]) + int(fields[12])  # utime + stime (proc(5) fields 14, 15)
                rss = 0
                for line in open(f"/proc/{pid}/status"):
                    if line.startswith("VmRSS:"):
                        rss = int(line.split()[1])
                f.write(f"{t:.3f},{pid},{ticks},{rss},{load1}\n")
            except (FileNotFoundError, ProcessLookupError, ValueError):
                pass
        f.flush()
        time.sleep(0.5)
PY
)

# bench_up_sampled NAME ARGS... : runs `ridanet up ARGS --summary --run-dir --quiet` with the sampler.
bench_up_sampled() {
  local name="$1"; shift
  local dir="${BENCH_OUT}/${name}"
  rm -rf "${dir}"; mkdir -p "${BENCH_OUT}"
  echo "\$ ridanet up $* --summary ${dir}.json --run-dir ${dir} --quiet"
  local rc=0
  "${RIDANET_BIN}/ridanet" up "$@" --summary "${dir}.json" --run-dir "${dir}" --quiet \
    > "${dir}.out" 2>&1 &
  local up=$!
  python3 -c "${BENCH_SAMPLER_PY}" "${dir}" "${up}" "${dir}.samples.csv" &
  local sampler=$!
  wait "${up}" || rc=$?
  wait "${sampler}" || true
  echo "# exit code ${rc}; load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
  if [[ ${rc} -ne 0 ]]; then tail -5 "${dir}.out"; fi
  return 0
}

# bench_report NAME : summary + logs + samples -> the numbers, human-readable and as JSON.
BENCH_REPORT_PY=$(cat <<'PY'
import json, os, re, sys, glob, statistics
name, out = sys.argv[1], sys.argv[2]
d = os.path.join(out, name)
try:
    s = json.load(open(d + ".json"))
except Exception as e:
    print(f"{name}: no summary ({e}); see {d}.out"); sys.exit(0)
run = s["run"]; n = run["stations"]; dur = run["duration_s"]
st = {x["station_id"]: x for x in s["stations"]}
# Late frames out of the frames heard: the stations' own counters (summary "fidelity").
fid = s.get("fidelity", {})
late_sum = fid.get("frames_late", 0); heard = fid.get("frames_heard", 0)
decisive = fid.get("frames_late_decisive", 0)
# Samples: CPU over the steady part (after all matched + 1 s, to the last sample), RSS peak.
rows = [l.strip().split(",") for l in open(d + ".samples.csv")][1:]
rows = [(float(a), int(b), int(c), int(e), float(g)) for a, b, c, e, g in rows]
hz = os.sysconf("SC_CLK_TCK")
by_t = {}
for t, pid, ticks, rss, l1 in rows:
    by_t.setdefault(t, []).append((pid, ticks, rss, l1))
ts = sorted(by_t)
procs = run["processes"]
full = [t for t in ts if len(by_t[t]) == procs]
cpu_pct = float("nan"); rss_peak_kb = 0; loads = [by_t[t][0][3] for t in ts] or [float("nan")]
if full:
    rss_peak_kb = max(sum(r for _, _, r, _ in by_t[t]) for t in full)
    t_match = full[0] + run.get("startup_to_all_matched_s", 0) + 1.0
    win = [t for t in full if t >= t_match] or full
    a, b = win[0], win[-1]
    if b > a:
        ta = {p: k for p, k, _, _ in by_t[a]}; tb = {p: k for p, k, _, _ in by_t[b]}
        cpu_pct = 100.0 * sum(tb[p] - ta.get(p, tb[p]) for p in tb) / hz / (b - a)
res = dict(name=name, stations=n, processes=procs, dds=run["dds"], time_scale=run["time_scale"],
           duration_s=dur, startup_to_all_matched_s=run.get("startup_to_all_matched_s"),
           sent=s["sent"], delivered=s["delivered"], missing=s["missing"], in_flight=s["in_flight"],
           goodput_bps=s["goodput_bps"], offered_bps=s.get("offered_bps"),
           latency_ms=s["latency_ms"], rx_late=late_sum, rx_late_decisive=decisive, frames_heard=heard,
           rx_late_share=(late_sum / heard if heard else None),
           cpu_pct_of_one_core=cpu_pct, cpu_pct_per_station=cpu_pct / n,
           rss_total_peak_mb=rss_peak_kb / 1024, rss_per_station_mb=rss_peak_kb / 1024 / n,
           rss_per_process_mb=rss_peak_kb / 1024 / procs,
           load1_min=min(loads), load1_max=max(loads))
json.dump(res, open(d + ".result.json", "w"), indent=1)
print(f"{name}: {n} stations in {procs} processes ({run['dds']}, time scale {run['time_scale']}), "
      f"all matched after {run.get('startup_to_all_matched_s', float('nan')):.2f} s")
print(f"  sent {s['sent']} delivered {s['delivered']} missing {s['missing']} in_flight {s['in_flight']} "
      f"goodput {s['goodput_bps']:.0f} b/s latency p50/p99/max {s['latency_ms']['p50']:.2f}/"
      f"{s['latency_ms']['p99']:.2f}/{s['latency_ms']['max']:.2f} ms (model time)")
print(f"  rx_late {late_sum} of {heard} candidate frames heard ({100*res['rx_late_share'] if heard else float('nan'):.1f} %), "
      f"{decisive} of them after a decision they could change ({100*decisive/heard if heard else float('nan'):.2f} %)")
print(f"  CPU {cpu_pct:.1f} % of one core in total, {cpu_pct/n:.2f} % per station (steady part); "
      f"RSS peak {rss_peak_kb/1024:.1f} MB total, {rss_peak_kb/1024/n:.2f} MB per station, "
      f"{rss_peak_kb/1024/procs:.1f} MB per process; load1 during run {min(loads):.2f}..{max(loads):.2f}")
PY
)
bench_report() { python3 -c "${BENCH_REPORT_PY}" "$1" "${BENCH_OUT}"; }
