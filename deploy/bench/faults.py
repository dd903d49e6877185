#!/usr/bin/env python3
"""The fault campaign of deploy/bench/faults.sh (issue 14 part 4), one case per call.

Runs the whole system (`ridanet up --source capsule`: capsule, motor, radios, navigator), injects
one kind of fault into it while it runs, and reports per fault:
  - detection: from the fault to the first "neighbour V not alive (DDS liveliness; ...)" line of a
    neighbour's log;
  - reroute: from the fault to the first "route change (uplink) ... V -> W" line (a station below
    V stops sending to it);
  - rejoin: from the restart (or SIGCONT) to the first "neighbour V alive again" line;
and per run: `ridanet verify` (the surface's log against the capsule's: missing = samples
unaccounted, duplicates, backfilled), the summary's fidelity block and max lag, the backfill
ranges asked again (and redundant answers) and the navigator's command re-sends.

Times are stamped here, on CLOCK_MONOTONIC, as the lines appear in the logs (polled every
10 ms: the figures are good to about 10 ms). Standard library only.

Cases (CASE [ARG]):
  storm            every --storm-period-s for --storm-s, SIGKILL a random middle relay and start
                   it again at once with the launcher's command line (processes.json)
  freeze SECONDS   SIGSTOP relay --victim, SIGCONT after SECONDS
  starve PERCENT   relay --victim in a cgroup (v1 cpu controller) with cpu.cfs_quota_us =
                   PERCENT of one core, for --starve-s
  capsule          SIGKILL the capsule during the R-IDA rotation, start it again at once
  net KIND VALUE   (inside tests/support/hosts_sandbox.sh 3) the string across three hosts;
                   on both directions of host h1's link: loss PERCENT | rate KBIT | reorder
                   PERCENT (see faults.sh for what the kernel here can and cannot do)
"""
import argparse
import glob
import json
import os
import random
import re
import signal
import subprocess
import sys
import time

NOT_ALIVE = re.compile(r"station (\d+): neighbour (\d+) not alive")
ALIVE_AGAIN = re.compile(r"station (\d+): neighbour (\d+) alive again")
BACKFILL_FINAL = re.compile(r"backfill requests (\d+) \(asked again (\d+), redundant answers (\d+)")
ROUTE = re.compile(r"station (\d+): route change \((uplink|downlink)\) at ([0-9.]+) s: (\d+) -> (\d+)")


class Logs:
    """Every line of every log of the run folder, stamped with CLOCK_MONOTONIC when first seen."""

    def __init__(self, run_dir):
        self.run_dir = run_dir
        self.offsets = {}
        self.partial = {}
        self.lines = []  # (t, file, line)

    def poll(self):
        for path in glob.glob(os.path.join(self.run_dir, "logs", "*.log")):
            try:
                with open(path, "rb") as f:
                    f.seek(self.offsets.get(path, 0))
                    data = f.read()
            except FileNotFoundError:
                continue
            if not data:
                continue
            self.offsets[path] = self.offsets.get(path, 0) + len(data)
            text = self.partial.get(path, "") + data.decode("utf-8", "replace")
            *whole, rest = text.split("\n")
            self.partial[path] = rest
            now = time.monotonic()
            for line in whole:
                self.lines.append((now, os.path.basename(path), line))

    def first(self, pattern, after, pred=lambda m: True, before=None):
        for t, _, line in self.lines:
            if t < after:
                continue
            if before is not None and t >= before:
                return None
            m = pattern.search(line)
            if m and pred(m):
                return t, m
        return None


def wait_until(cond, timeout_s, logs=None, step_s=0.01):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if logs:
            logs.poll()
        if cond():
            return True
        time.sleep(step_s)
    return False


def pause(seconds, logs):
    """Lets wall time pass while the logs are stamped."""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        logs.poll()
        time.sleep(min(0.01, max(0.0, end - time.monotonic())))


def processes(run_dir):
    with open(os.path.join(run_dir, "processes.json")) as f:
        return {p["name"]: p for p in json.load(f)["processes"]}


class Restarts:
    """Processes this script started again; each ends with the run or is stopped by its PID."""

    def __init__(self, run_dir):
        self.run_dir = run_dir
        self.children = []
        self.count = {}

    def start(self, proc):
        k = self.count.get(proc["name"], 0) + 1
        self.count[proc["name"]] = k
        log = os.path.join(self.run_dir, "logs", f"{proc['name']}.restart-{k}.log")
        out = open(log, "wb")
        child = subprocess.Popen(proc["argv"], stdout=out, stderr=subprocess.STDOUT)
        out.close()
        self.children.append(child)
        return child

    def stop_all(self):
        for c in self.children:
            if c.poll() is None:
                try:
                    c.wait(timeout=10)  # they end by themselves once the launcher is gone
                except subprocess.TimeoutExpired:
                    c.send_signal(signal.SIGTERM)
                    try:
                        c.wait(timeout=10)
                    except subprocess.TimeoutExpired:
                        c.kill()
                        c.wait()


def fault_figures(logs, victim, t_fault, t_back=None, t_next=None):
    """Detection, reroute and (after t_back) rejoin of one fault of station `victim`, each
    looked for before `t_next`, the victim's next fault: a line after it is that fault's (a
    storm kills the same relay again, and a kill whose restart is back before any neighbour
    counts it gone has no loss line of its own; it is "none seen", not the next kill's)."""
    f = {"victim": victim}
    d = logs.first(NOT_ALIVE, t_fault, lambda m: int(m.group(2)) == victim, t_next)
    f["detect_s"] = round(d[0] - t_fault, 3) if d else None
    f["detected_by"] = int(d[1].group(1)) if d else None
    r = logs.first(ROUTE, t_fault,
                   lambda m: m.group(2) == "uplink" and int(m.group(4)) == victim, t_next)
    f["reroute_s"] = round(r[0] - t_fault, 3) if r else None
    f["rerouted"] = f"{r[1].group(1)}: {r[1].group(4)} -> {r[1].group(5)}" if r else None
    if t_back is not None:
        a = logs.first(ALIVE_AGAIN, t_back, lambda m: int(m.group(2)) == victim, t_next)
        f["rejoin_s"] = round(a[0] - t_back, 3) if a else None
        b = logs.first(ROUTE, t_back,
                       lambda m: m.group(2) == "uplink" and int(m.group(5)) == victim, t_next)
        f["route_back_s"] = round(b[0] - t_back, 3) if b else None
    return f


def run_case(a):
    run_dir = os.path.abspath(a.run_dir)
    summary = run_dir + ".json"
    up = [os.path.join(a.bin, "ridanet"), "up", "--source", "capsule", "--dds", a.dds,
          "--duration", str(a.duration), "--seed", str(a.seed),
          "--run-dir", run_dir, "--summary", summary, "--quiet"]
    if a.case == "net":
        # Six radios, two per host (as tests/services/test_hosts_string.cpp): h1 holds relays 2, 3.
        up += ["--hosts", a.hosts, "--stations", "6", "--spacing-m", "27.42",
               "--pipe-id-mm", "108.6"]
    elif a.scenario:
        up += ["--scenario", a.scenario]
    else:
        # 5" pipe, a relay every 3 joints: two spacings (54.8 m) still close, so a station
        # reaches past one dead neighbour (docs/station.md, "Route-around").
        up += ["--stations", str(a.stations), "--spacing-m", "27.42", "--pipe-id-mm", "108.6"]
    up += a.up_arg
    print("$ " + " ".join(up), flush=True)
    t_launch = time.monotonic()
    launcher = subprocess.Popen(up, stdout=open(run_dir + ".out", "wb"), stderr=subprocess.STDOUT)
    logs = Logs(run_dir)
    restarts = Restarts(run_dir)
    result = {"case": a.case, "arg": a.arg, "dds": a.dds, "faults": []}
    load = [float(open("/proc/loadavg").read().split()[0])]
    try:
        # Running once the surface has logged a delivered sample.
        sdlog = os.path.join(run_dir, "surface.sdlog")
        if not wait_until(lambda: os.path.exists(sdlog) and os.path.getsize(sdlog) > 64, 120,
                          logs):
            raise SystemExit(f"faults.py: {sdlog} never grew within 120 s; see {run_dir}.out")
        t_run = time.monotonic()
        result["launch_to_first_sample_s"] = round(t_run - t_launch, 2)
        pause(a.lead_s, logs)
        procs = processes(run_dir)
        stations = sorted(int(n.split("-")[1]) for n in procs if n.startswith("relay-"))
        middle = stations[1:-1]
        rng = random.Random(a.seed)
        if a.case == "storm":
            pid_of = {f"relay-{k}": procs[f"relay-{k}"]["pid"] for k in middle}
            t_end = time.monotonic() + a.storm_s
            while time.monotonic() < t_end:
                v = rng.choice(middle)
                name = f"relay-{v}"
                t0 = time.monotonic()
                try:
                    os.kill(pid_of[name], signal.SIGKILL)
                except ProcessLookupError:
                    pass
                pid_of[name] = restarts.start(procs[name]).pid
                result["faults"].append({"t_s": round(t0 - t_run, 2), "victim": v, "t0": t0,
                                         "t_back": t0})
                pause(max(0.0, t0 + a.storm_period_s - time.monotonic()), logs)
                load.append(float(open("/proc/loadavg").read().split()[0]))
        elif a.case == "freeze":
            v = a.victim
            pid = procs[f"relay-{v}"]["pid"]
            t0 = time.monotonic()
            os.kill(pid, signal.SIGSTOP)
            try:
                pause(float(a.arg[0]), logs)
            finally:  # never leave it frozen
                t1 = time.monotonic()
                os.kill(pid, signal.SIGCONT)
            result["faults"].append({"t_s": round(t0 - t_run, 2), "victim": v, "t0": t0,
                                     "t_back": t1, "frozen_s": round(t1 - t0, 3)})
        elif a.case == "starve":
            v = a.victim
            pid = procs[f"relay-{v}"]["pid"]
            cg = f"/sys/fs/cgroup/cpu/ridanet-faults-{os.getpid()}"
            os.mkdir(cg)
            try:
                period = int(open(os.path.join(cg, "cpu.cfs_period_us")).read())
                quota = max(1000, int(period * float(a.arg[0]) / 100.0))
                open(os.path.join(cg, "cpu.cfs_quota_us"), "w").write(str(quota))
                t0 = time.monotonic()
                open(os.path.join(cg, "cgroup.procs"), "w").write(str(pid))
                pause(a.starve_s, logs)
                t1 = time.monotonic()
                open("/sys/fs/cgroup/cpu/cgroup.procs", "w").write(str(pid))
                stat = dict(l.split() for l in open(os.path.join(cg, "cpu.stat")))
                result["faults"].append({"t_s": round(t0 - t_run, 2), "victim": v, "t0": t0,
                                         "t_back": t1, "quota_us": quota, "period_us": period,
                                         "nr_throttled": int(stat["nr_throttled"]),
                                         "nr_periods": int(stat["nr_periods"]),
                                         "throttled_s": int(stat["throttled_time"]) * 1e-9})
            finally:  # back in the root cgroup, whatever happened, before the cgroup goes
                try:
                    open("/sys/fs/cgroup/cpu/cgroup.procs", "w").write(str(pid))
                except OSError:
                    pass  # it ended
                os.rmdir(cg)
        elif a.case == "capsule":
            # The rotation runs from --rida-after-s after the alignment; kill mid-rotation.
            pause(a.capsule_kill_at_s - a.lead_s, logs)
            p = procs["capsule"]
            t0 = time.monotonic()
            os.kill(p["pid"], signal.SIGKILL)
            restarts.start(p)
            result["faults"].append({"t_s": round(t0 - t_run, 2), "victim": "capsule", "t0": t0})
        elif a.case == "net":
            # The impairment is on for --net-s, on h1's eth0 (what h1 sends) and on h1-sw (what
            # the bridge sends to h1), then removed.
            kind, value = a.arg[0], float(a.arg[1])
            t0 = time.monotonic()
            if kind != "none":  # none: the control run, nothing on the link
                tc_on(kind, value)
            probe_out = run_dir + ".probe.json"
            me = os.path.abspath(__file__)
            rx = subprocess.Popen(["ip", "netns", "exec", "ridanet-h0", sys.executable, me,
                                   "probe-rx", probe_out, str(a.net_s + 1)])
            tx = subprocess.Popen(["ip", "netns", "exec", "ridanet-h1", sys.executable, me,
                                   "probe-tx", str(a.net_s - 1)])
            pause(a.net_s, logs)
            stats = tc_stats()
            tc_off()
            t1 = time.monotonic()
            tx.wait()
            rx.wait()
            probe = json.load(open(probe_out)) if os.path.exists(probe_out) else None
            result["faults"].append({"t_s": round(t0 - t_run, 2), "victim": "h1", "t0": t0,
                                     "t_back": t1, "kind": kind, "value": value, "tc": stats,
                                     "probe": probe})
        # The logs are stamped until the end: what follows a fault (rejoin) comes after it.
        if not wait_until(lambda: launcher.poll() is not None, a.duration + 120, logs):
            raise SystemExit(f"faults.py: ridanet up did not end; see {run_dir}.out")
        if launcher.returncode != 0:
            result["launcher_exit"] = launcher.returncode
    finally:
        if launcher.poll() is None:
            launcher.send_signal(signal.SIGTERM)
            launcher.wait(timeout=30)
        restarts.stop_all()
        if a.case == "net":
            tc_off()
    logs.poll()
    for i, f in enumerate(result["faults"]):
        if isinstance(f["victim"], int):
            t_next = next((g["t0"] for g in result["faults"][i + 1:] if g["victim"] == f["victim"]),
                          None)
            f.update(fault_figures(logs, f["victim"], f["t0"], f.get("t_back"), t_next))
        if "t_back" in f:
            # What the stations made of it: liveliness losses and route changes in the window.
            win = [(t, l) for t, _, l in logs.lines if f["t0"] <= t <= f["t_back"] + 3.0]
            f["not_alive_lines"] = sum(1 for _, l in win if NOT_ALIVE.search(l))
            f["route_change_lines"] = sum(1 for _, l in win if ROUTE.search(l))
        f.pop("t0", None)
        f.pop("t_back", None)
    result["load1_min_max"] = [min(load), max(load + [float(open("/proc/loadavg").read().split()[0])])]
    v = subprocess.run([os.path.join(a.bin, "ridanet"), "verify", run_dir, "--json"],
                       capture_output=True, text=True)
    ver = json.loads(v.stdout) if v.stdout.strip() else {"error": v.stderr}
    result["verify"] = {k: ver.get(k) for k in ("capsule_samples", "surface_samples", "matched",
                                                 "mismatched", "missing", "backfilled",
                                                 "duplicates", "not_in_capsule",
                                                 "missing_ranges", "capsule_log")}
    try:
        s = json.load(open(summary))
        result["fidelity"] = {k: s.get("fidelity", {}).get(k)
                              for k in ("promise_violations", "promise_voids", "frames_late")}
        result["max_lag_s"] = s.get("run", {}).get("max_lag_s")
        result["end_lag_s"] = s.get("run", {}).get("end_lag_s")
        result["nav"] = {k: s.get("nav", {}).get(k)
                         for k in ("stops", "final_azimuth_error_deg", "final_azimuth_sigma_deg")}
        result["motor_accepted"] = s.get("motor", {}).get("accepted")
    except (FileNotFoundError, json.JSONDecodeError) as e:
        result["summary_error"] = str(e)
    # Re-asks of backfill (the surface's final line) and re-sends of the R-IDA command
    # (navigator.json): what the string's losses on the downlink cost.
    for path in glob.glob(os.path.join(run_dir, "logs", "relay-*.log")):
        for line in open(path, errors="replace"):
            m = BACKFILL_FINAL.search(line)
            if m:
                result["backfill_requests"] = int(m.group(1))
                result["backfill_reasked"] = int(m.group(2))
                result["backfill_redundant"] = int(m.group(3))
    try:
        nj = json.load(open(os.path.join(run_dir, "navigator.json")))
        result["commands"] = {k: nj.get(k) for k in ("commands_sent", "commands_resent",
                                                     "commands_acknowledged",
                                                     "commands_abandoned")}
    except (FileNotFoundError, json.JSONDecodeError):
        pass
    if a.case == "capsule":
        # The capsule's downtime: model time with no sample at all (what the navigator consumed,
        # in sequence order: the sequence goes on after the restart, the sample times jump).
        import csv
        gaps, prev = [], None
        with open(os.path.join(run_dir, "navigator-input.csv")) as f:
            for row in csv.DictReader(f):
                t = int(row["time_ns"])
                if prev is not None and t - prev[1] > int(row["interval_ns"]) * 3 // 2:
                    gaps.append({"after_sequence": prev[0], "from_s": prev[1] * 1e-9,
                                 "to_s": t * 1e-9, "gap_s": round((t - prev[1]) * 1e-9, 3)})
                prev = (int(row["seq"]), t)
        result["sample_time_gaps"] = gaps
    with open(run_dir + ".faults.json", "w") as f:
        json.dump(result, f, indent=1)
    report(result)
    return result


def stat_of(values):
    vs = sorted(x for x in values if x is not None)
    if not vs:
        return "—"
    return f"{vs[len(vs) // 2]:.2f} (min {vs[0]:.2f}, max {vs[-1]:.2f}, n {len(vs)})"


def report(r):
    fs = r["faults"]
    v = r["verify"]
    print(f"# {r['case']} {' '.join(r['arg'])} [{r['dds']}]: {len(fs)} fault(s), "
          f"load {r['load1_min_max'][0]:.1f}-{r['load1_min_max'][1]:.1f}")
    for key in ("detect_s", "reroute_s", "rejoin_s", "route_back_s"):
        if any(key in f for f in fs):
            missed = sum(1 for f in fs if key in f and f[key] is None)
            print(f"  {key}: median {stat_of(f.get(key) for f in fs)}; none seen: {missed}")
    for f in fs if r["case"] != "storm" else []:
        extra = {k: f[k] for k in ("frozen_s", "nr_throttled", "nr_periods", "throttled_s",
                                   "kind", "value", "tc", "probe", "not_alive_lines",
                                   "route_change_lines") if k in f}
        if extra:
            print(f"  fault at {f['t_s']} s: {json.dumps(extra)}")
    print(f"  verify: capsule {v['capsule_samples']} surface {v['surface_samples']} matched "
          f"{v['matched']} mismatched {v['mismatched']} missing {v['missing']} duplicates "
          f"{v['duplicates']} backfilled {v['backfilled']} ranges {v['missing_ranges']}")
    if "sample_time_gaps" in r:
        print(f"  sample time gaps (capsule down): {r['sample_time_gaps']}")
    print(f"  fidelity {r.get('fidelity')} max lag {r.get('max_lag_s')} s; nav {r.get('nav')}; "
          f"motor accepted {r.get('motor_accepted')}; launcher exit "
          f"{r.get('launcher_exit', 0)}")
    print(f"  backfill requests {r.get('backfill_requests')} (asked again "
          f"{r.get('backfill_reasked')}, redundant answers {r.get('backfill_redundant')}); "
          f"commands {r.get('commands')}", flush=True)


# --- the hosts' link (tc inside the sandbox) ---------------------------------------------------
# What this kernel has (probed): htb, tbf, red, choke, pfifo, bfifo, clsact; classifiers u32 and
# bpf (classic BPF bytecode); no netem, no gact/police actions, no matchall/flower.
# - loss: a classic-BPF filter (`ld rand`, SKF_AD_RANDOM) sends a random share of the packets
#   into an htb class whose leaf is a pfifo of limit 0, which drops every packet it is given;
# - rate: every packet through an htb class of RATE kbit/s with the smallest burst: a narrow
#   link, whose delay is serialisation plus queueing (not a fixed latency: netem is missing);
# - reorder: a random share through such a narrow class (400 kbit/s), the rest straight on, so
#   held packets are overtaken.
LINKS = [("ridanet-h1", "eth0"), (None, "h1-sw")]


def sh(cmd, netns=None, check=True):
    if netns:
        cmd = ["ip", "netns", "exec", netns] + cmd
    return subprocess.run(cmd, check=check, capture_output=True, text=True)


def rand_below_program(share, classid_minor):
    """Classic BPF: A = random u32; A < share * 2^32 -> class 1:minor, else no match."""
    k = min(0xFFFFFFFF, int(share * 2 ** 32))
    ld_rand = 0xFFFFF000 + 56  # SKF_AD_OFF + SKF_AD_RANDOM (linux/filter.h)
    return f"4,32 0 0 {ld_rand},53 1 0 {k},6 0 0 {0x10000 + classid_minor},6 0 0 0"


def tc_on(kind, value):
    for netns, dev in LINKS:
        sh(["tc", "qdisc", "add", "dev", dev, "root", "handle", "1:", "htb", "default", "1",
            "r2q", "1000000"], netns)
        sh(["tc", "class", "add", "dev", dev, "parent", "1:", "classid", "1:1", "htb", "rate",
            "10gbit"], netns)
        if kind == "loss":
            sh(["tc", "class", "add", "dev", dev, "parent", "1:", "classid", "1:2", "htb", "rate",
                "10gbit"], netns)
            sh(["tc", "qdisc", "add", "dev", dev, "parent", "1:2", "handle", "20:", "pfifo",
                "limit", "0"], netns)
            sh(["tc", "filter", "add", "dev", dev, "parent", "1:", "protocol", "ip", "prio", "1",
                "bpf", "bytecode", rand_below_program(value / 100.0, 2), "classid", "1:2"], netns)
        elif kind == "rate":
            sh(["tc", "qdisc", "del", "dev", dev, "root"], netns)
            sh(["tc", "qdisc", "add", "dev", dev, "root", "handle", "1:", "htb", "default", "1",
                "r2q", "1000000"], netns)
            sh(["tc", "class", "add", "dev", dev, "parent", "1:", "classid", "1:1", "htb", "rate",
                f"{int(value)}kbit", "burst", "1", "cburst", "1"], netns)
        elif kind == "reorder":
            sh(["tc", "class", "add", "dev", dev, "parent", "1:", "classid", "1:3", "htb", "rate",
                "400kbit", "burst", "1", "cburst", "1"], netns)
            sh(["tc", "filter", "add", "dev", dev, "parent", "1:", "protocol", "ip", "prio", "1",
                "bpf", "bytecode", rand_below_program(value / 100.0, 3), "classid", "1:3"], netns)
        elif kind == "htb":
            pass  # the qdisc alone, every packet through its 10 Gbit/s class: the control
        else:
            raise SystemExit(f"faults.py: net {kind}: use loss, rate, reorder or htb")


def tc_stats():
    out = {}
    for netns, dev in LINKS:
        r = sh(["tc", "-s", "class", "show", "dev", dev], netns, check=False).stdout
        classes = {}
        for m in re.finditer(r"class htb (1:\d+).*?\n\s*Sent (\d+) bytes (\d+) pkt \(dropped (\d+), "
                             r"overlimits (\d+)", r, re.S):
            classes[m.group(1)] = {"pkt": int(m.group(3)), "dropped": int(m.group(4)),
                                   "overlimits": int(m.group(5))}
        out[f"{netns or 'sandbox'}:{dev}"] = classes
    return out


def tc_off():
    for netns, dev in LINKS:
        sh(["tc", "qdisc", "del", "dev", dev, "root"], netns, check=False)


# --- a probe flow through the impaired link ----------------------------------------------------
# One kernel, one CLOCK_MONOTONIC in every namespace: a datagram's one-way delay is receipt minus
# the send time it carries. 50 datagrams of 100 octets a second from h1 to h0 (out through h1's
# eth0), sharing the queue with the string's traffic.
PROBE_PORT = 7399


def probe_rx(out_path, seconds):
    import socket
    import struct
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("10.77.0.1", PROBE_PORT))
    s.settimeout(0.5)
    delays, seqs = [], []
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        try:
            d, _ = s.recvfrom(2048)
        except OSError:
            continue
        seq, t = struct.unpack("!Id", d[:12])
        delays.append(time.monotonic() - t)
        seqs.append(seq)
    sent = max(seqs) + 1 if seqs else 0
    late = sum(1 for i in range(1, len(seqs)) if seqs[i] < max(seqs[:i]))
    delays.sort()
    q = lambda f: round(delays[min(len(delays) - 1, int(f * len(delays)))] * 1e3, 2) if delays else None
    json.dump({"sent_at_least": sent, "received": len(seqs), "lost": sent - len(set(seqs)),
               "out_of_order": late, "delay_ms_p50": q(0.5), "delay_ms_p99": q(0.99),
               "delay_ms_max": q(1.0)}, open(out_path, "w"))


def probe_tx(seconds):
    import socket
    import struct
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    end = time.monotonic() + seconds
    i = 0
    while time.monotonic() < end:
        s.sendto(struct.pack("!Id", i, time.monotonic()) + b"p" * 88, ("10.77.0.1", PROBE_PORT))
        i += 1
        time.sleep(0.02)


def table(paths):
    """One markdown row per case from the *.faults.json files a campaign left."""
    def med(fs, key):
        vs = sorted(f[key] for f in fs if f.get(key) is not None)
        if not vs:
            return "—"
        return f"{vs[len(vs) // 2]:.2f}" + (f" ({vs[0]:.2f}–{vs[-1]:.2f})" if len(vs) > 1 else "")
    print("| case | vendor | faults | detection s | reroute s | back s | unaccounted (missing "
          "before the last 2) | duplicates | backfilled | violations / late frames | max lag s "
          "| load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for path in paths:
        r = json.load(open(path))
        fs, v, fid = r["faults"], r["verify"], r.get("fidelity") or {}
        last = (v["capsule_samples"] or 0) - 1
        unacc = sum(rg["last"] - max(rg["first"], last - 1) + 1 if rg["last"] >= last - 1 else 0
                    for rg in v["missing_ranges"] or [])
        unacc = (v["missing"] or 0) - unacc
        back = med(fs, "route_back_s") if any("route_back_s" in f for f in fs) else "—"
        print(f"| {r['case']} {' '.join(r['arg'])} | {r['dds']} | {len(fs)} | "
              f"{med(fs, 'detect_s')} | {med(fs, 'reroute_s')} | {back} | {unacc} of "
              f"{v['capsule_samples']} | {v['duplicates']} | {v['backfilled']} | "
              f"{fid.get('promise_violations')} / {fid.get('frames_late')} | "
              f"{(r.get('max_lag_s') or 0):.2f} | {r['load1_min_max'][0]:.0f}–"
              f"{r['load1_min_max'][1]:.0f} |")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    if len(sys.argv) > 1 and sys.argv[1] == "table":
        table(sys.argv[2:])
        return
    if len(sys.argv) > 1 and sys.argv[1] in ("probe-rx", "probe-tx"):
        if sys.argv[1] == "probe-rx":
            probe_rx(sys.argv[2], float(sys.argv[3]))
        else:
            probe_tx(float(sys.argv[2]))
        return
    p.add_argument("case", choices=["storm", "freeze", "starve", "capsule", "net"])
    p.add_argument("arg", nargs="*")
    p.add_argument("--bin", required=True)
    p.add_argument("--run-dir", required=True)
    p.add_argument("--dds", default="cyclonedds")
    p.add_argument("--scenario")
    p.add_argument("--hosts")
    p.add_argument("--duration", type=float, default=100)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--lead-s", type=float, default=10, help="run time before the first fault")
    p.add_argument("--stations", type=int, default=7)
    p.add_argument("--victim", type=int, default=3)
    p.add_argument("--storm-s", type=float, default=60)
    p.add_argument("--storm-period-s", type=float, default=2)
    p.add_argument("--starve-s", type=float, default=30)
    p.add_argument("--net-s", type=float, default=30)
    p.add_argument("--capsule-kill-at-s", type=float, default=60)
    p.add_argument("--up-arg", action="append", default=[], help="more `ridanet up` arguments")
    a = p.parse_args()
    r = run_case(a)
    ok = r.get("launcher_exit", 0) == 0
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
