#!/usr/bin/env python3
"""Runs our SDP solver, CSDP and SDPA one after another on the same SDPA files, single-threaded,
and writes docs/benchmarks/sdp.md.  Regenerate with:

    python3 tools/benchmarks/sdp.py --build build

Each solver runs as its own process (as a user would run it; ours is build/tools/trailercert-sdp,
the solver's own executable, as CSDP's and SDPA's are theirs); the time is the best wall time of
--repeat runs from spawn to exit, the peak memory the resident set size that /usr/bin/time reports.  The Google
Benchmark section comes from build/tests/sdp/bench_sdp (in-process, median of repetitions).
"""
import argparse
import datetime
import json
import math
import os
import platform
import re
import select
import signal
import subprocess
import sys
import tempfile
import time

ENV = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", GOTO_NUM_THREADS="1")
FULL = 1e-7  # all six DIMACS errors at or below this: full accuracy
SHIFT = 0.01  # seconds added to both times of a ratio, so that tiny problems do not dominate
TIMEOUT = 3600  # seconds per run


def timed(cmd, repeat):
    """Best wall time over `repeat` runs, the peak RSS (KiB) and the output of the last run.

    The clock runs from posix_spawn to the child's exit, so that nothing but the solver's own
    process is timed (through subprocess and /usr/bin/time the harness added about 3 ms to every
    run, of both solvers alike).  The exit is awaited on a pidfd, which wakes at once, with the
    old timeout.  The peak RSS comes from one more run under /usr/bin/time: a spawned child's
    ru_maxrss would count this interpreter's memory, which the child shares until exec.  A
    solver that cannot be started, or that hangs, gets an infinite time and no output (its row
    then says it failed).
    """
    best = math.inf
    with tempfile.TemporaryDirectory() as tmp:
        files = (os.path.join(tmp, "stdout"), os.path.join(tmp, "stderr"), os.path.join(tmp, "time"))
        actions = [(os.POSIX_SPAWN_OPEN, fd, name, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
                   for fd, name in ((1, files[0]), (2, files[1]))]
        for _ in range(repeat):
            start = time.perf_counter()
            try:
                pid = os.posix_spawnp(cmd[0], cmd, ENV, file_actions=actions)
            except OSError:
                return math.inf, 0, ""
            pidfd = os.pidfd_open(pid)
            try:
                exited = select.select([pidfd], [], [], TIMEOUT)[0]
            finally:
                os.close(pidfd)
            if not exited:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                return math.inf, 0, ""
            os.waitpid(pid, 0)
            best = min(best, time.perf_counter() - start)
        out = ""
        for name in files[:2]:
            with open(name, errors="replace") as f:
                out += f.read()
        subprocess.run(["/usr/bin/time", "-f", "%M", "-o", files[2]] + cmd, env=ENV, capture_output=True,
                       timeout=TIMEOUT)
        with open(files[2]) as f:
            lines = [l for l in f.read().split("\n") if l.strip().isdigit()]
        peak = int(lines[-1]) if lines else 0
    return best, peak, out


def run_ours(exe, path, repeat):
    t, mem, out = timed([exe, path, "--json"], repeat)
    try:
        j = json.loads(out[out.index("{"):out.rindex("}") + 1])
    except ValueError:
        return {"status": "crashed", "time": t, "mem": mem, "dimacs": None, "iterations": None}
    d = [abs(x) if x is not None else math.inf for x in j["dimacs"]]
    return {"status": j["status"], "time": t, "mem": mem, "dimacs": d, "iterations": j["iterations"],
            "pobj": j["primal_objective"]}


def run_csdp(path, repeat):
    t, mem, out = timed(["csdp", path], repeat)
    status = "failed"
    if "Partial Success" in out:
        status = "reduced accuracy"
    elif "Success: SDP solved" in out:
        status = "success"
    elif "primal infeasible" in out.lower():
        status = "primal infeasible"
    elif "dual infeasible" in out.lower():
        status = "dual infeasible"
    m = re.search(r"DIMACS error measures:\s*(.*)", out)
    dimacs = [abs(float(x)) for x in m.group(1).split()] if m else None
    return {"status": status, "time": t, "mem": mem, "dimacs": dimacs}


def run_sdpa(path, repeat):
    with tempfile.NamedTemporaryFile(suffix=".out") as of:
        t, mem, out = timed(["sdpa", path, of.name], repeat)
    m = re.search(r"phase\.value\s*=\s*(\S+)", out)
    return {"status": m.group(1) if m else "failed", "time": t, "mem": mem}


def full_accuracy(r):
    return r.get("dimacs") is not None and max(r["dimacs"]) <= FULL


def fmt_e(x):
    return "—" if x is None else f"{x:.1e}"


def google_benchmark(exe):
    if not exe or not os.path.exists(exe):
        return []
    p = subprocess.run([exe, "--benchmark_format=json", "--benchmark_repetitions=5",
                        "--benchmark_report_aggregates_only=true"], env=ENV, capture_output=True, text=True)
    try:
        data = json.loads(p.stdout)
    except ValueError:
        return []
    rows = []
    for b in data.get("benchmarks", []):
        if b.get("aggregate_name") == "median":
            rows.append((b["run_name"], b["real_time"], b["time_unit"], b.get("iterations"),
                         {k: v for k, v in b.items() if k in ("blocks", "variables", "solved")}))
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="the CMake build directory")
    ap.add_argument("--shared", default=os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared"))
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "..", "docs", "benchmarks", "sdp.md"))
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    exe = os.path.join(args.build, "tools", "trailercert-sdp")
    sdplib = os.path.join(args.shared, "data", "sdplib")
    lmi = os.path.join(args.shared, "data", "lmi")
    table = {}
    with open(os.path.join(sdplib, "optimal.tsv")) as f:
        next(f)
        for line in f:
            parts = line.rstrip("\n").split("\t")
            table[parts[0]] = parts[3]
    files = [(n, os.path.join(sdplib, n + ".dat-s")) for n in sorted(table)]
    files += [(os.path.splitext(os.path.basename(x))[0], os.path.join(lmi, x))
              for x in sorted(os.listdir(lmi)) if x.endswith(".dat-s")] if os.path.isdir(lmi) else []
    empty_process, _, _ = timed(["true"], 20)  # the clock's floor: spawning any process costs this
    rows = []
    for name, path in files:
        print(f"  {name} ...", file=sys.stderr, flush=True)
        rows.append((name, table.get(name, ""), run_ours(exe, path, args.repeat), run_csdp(path, args.repeat),
                     run_sdpa(path, args.repeat)))

    lines = []
    w = lines.append
    w("# SDP solver benchmark: trailercert vs CSDP and SDPA")
    w("")
    w(f"Generated {datetime.date.today().isoformat()} by `python3 tools/benchmarks/sdp.py --build {args.build}` "
      f"on {platform.machine()}, {os.cpu_count()} cores, {platform.platform()}; every solver single-threaded "
      "(OPENBLAS_NUM_THREADS=1, OMP_NUM_THREADS=1; CSDP 6.2 and SDPA 7.3 from Debian with OpenBLAS from "
      f"libopenblas0). Time: best wall time of {args.repeat} runs of the whole process, from spawn to exit "
      f"(an empty process, `true`, takes {empty_process * 1e3:.1f} ms by this clock). Memory: peak resident "
      "set size. Full accuracy: all six DIMACS errors ≤ 1e-7 (CSDP's normalization with 1 + max-norm; for "
      "SDPA, which prints no DIMACS errors, its phase pdOPT). Ratios: (ours + 0.01 s)/(peer + 0.01 s). "
      "Statuses are each solver's own words: CSDP calls SDPA's dual its primal, so it names infd1 "
      "'primal infeasible' and infp1 'dual infeasible' (SDPA: pUNBD/dUNBD); all three agree.")
    w("")
    w("| problem | optimum | ours | max DIMACS | iter | time s | MiB | CSDP | CSDP max DIMACS | CSDP s | CSDP MiB | SDPA | SDPA s | ours/CSDP | ours/SDPA |")
    w("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    ratios_csdp, ratios_sdpa, mem_ratios = [], [], []
    count = {"ours": 0, "csdp": 0, "sdpa": 0}
    feasible = 0
    for name, opt, o, c, s in rows:
        rc = (o["time"] + SHIFT) / (c["time"] + SHIFT)
        rs = (o["time"] + SHIFT) / (s["time"] + SHIFT)
        ratios_csdp.append(rc)
        ratios_sdpa.append(rs)
        if c["mem"]:
            mem_ratios.append(o["mem"] / c["mem"])
        has_opt = bool(opt) and "infeasible" not in opt
        if has_opt:
            feasible += 1
            count["ours"] += full_accuracy(o) and o["status"] in ("solved", "solved-inaccurate")
            count["csdp"] += full_accuracy(c)
            count["sdpa"] += s["status"] == "pdOPT"
        maxd = max(o["dimacs"]) if o.get("dimacs") else None
        cmax = max(c["dimacs"]) if c.get("dimacs") else None
        w(f"| {name} | {opt or '—'} | {o['status']} | {fmt_e(maxd) if has_opt or not opt else '—'} | {o['iterations']} | "
          f"{o['time']:.3f} | {o['mem'] / 1024:.1f} | {c['status']} | {fmt_e(cmax) if has_opt or not opt else '—'} | "
          f"{c['time']:.3f} | {c['mem'] / 1024:.1f} | {s['status']} | {s['time']:.3f} | {rc:.2f} | {rs:.2f} |")
    sgm = lambda r: math.exp(sum(math.log(x) for x in r) / len(r)) if r else float("nan")
    w("")
    w(f"**Full accuracy** on the {feasible} problems of the table with an optimum: ours {count['ours']}, "
      f"CSDP {count['csdp']}, SDPA (pdOPT) {count['sdpa']}.")
    w("")
    w(f"**Shifted geometric mean of the time ratios** over all {len(rows)} files: ours/CSDP "
      f"{sgm(ratios_csdp):.2f}, ours/SDPA {sgm(ratios_sdpa):.2f}. Geometric mean of the peak-memory ratio "
      f"ours/CSDP: {sgm(mem_ratios):.2f}.")
    gb = google_benchmark(os.path.join(args.build, "tests", "sdp", "bench_sdp"))
    if gb:
        w("")
        w("## In process (Google Benchmark, median of 5 repetitions)")
        w("")
        w("| benchmark | median | counters |")
        w("|---|---|---|")
        for name, t, unit, _, counters in gb:
            cs = ", ".join(f"{k} {v:g}" for k, v in sorted(counters.items()))
            w(f"| {name} | {t:.2f} {unit} | {cs} |")
    text = "\n".join(lines) + "\n"
    out = os.path.abspath(args.out)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, out)
    print(f"wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
