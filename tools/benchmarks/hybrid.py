#!/usr/bin/env python3
"""Benchmark of the lattice + controller hybrid analysis (`trailercert prune`) on the default
vehicle and lattice, with the dense and the sparse (CHOLMOD) Schur complement.

Builds lattices/specs/default.yaml once, then runs `trailercert prune` on it with the two shipped
controller certificates, --repeat times per linear solver, and records the times prune reports
(transition maps, pruning, graph-LMI bisection, certificate solve), the SDP size, the result
(min dwell, forbidden successions, rho values), the in-process check, and the wall and CPU time
of the process; then times `trailercert-check` on the hybrid certificate (median of 5).
Writes docs/benchmarks/hybrid.md.
Usage: python3 tools/benchmarks/hybrid.py --build build [--repeat 1]
"""
import argparse, datetime, json, os, platform, statistics, subprocess, tempfile, time

ap = argparse.ArgumentParser()
ap.add_argument("--build", default="build")
ap.add_argument("--repeat", type=int, default=1)
ap.add_argument("--out", default="docs/benchmarks/hybrid.md")
a = ap.parse_args()
cli = os.path.join(a.build, "tools", "trailercert")
checker = os.path.join(a.build, "tools", "trailercert-check")
vehicle = "models/vehicles/truck-dolly-trailer.yaml"
spec = "lattices/specs/default.yaml"
certificates = ["certificates/examples/truck-dolly-trailer-backward.json",
                "certificates/examples/truck-dolly-trailer-forward.json"]
solvers = ["dense", "sparse"]
check_repeat = 5
env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
loads = [os.getloadavg()[0]]


def run(cmd, parse=True):
    """Wall time, CPU time (user + system of the child) and the parsed --json output of one run."""
    before = os.times()
    t0 = time.perf_counter()
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = os.times()
    loads.append(os.getloadavg()[0])
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr[-4000:]}")
    cpu = (after.children_user - before.children_user) + (after.children_system - before.children_system)
    return wall, cpu, json.loads(p.stdout) if parse else None


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


med = statistics.median
runs = {s: [] for s in solvers}
checks = {}
with tempfile.TemporaryDirectory() as tmp:
    lattice = os.path.join(tmp, "lattice.json")
    print("building the lattice ...", flush=True)
    lattice_wall, _, _ = run([cli, "lattice", "build", vehicle, spec, "--out", lattice], parse=False)
    for s in solvers:
        hybrid = os.path.join(tmp, "h.json")
        for i in range(a.repeat):
            print(f"prune --linear-solver {s} ({i + 1}/{a.repeat}) ...", flush=True)
            runs[s].append(run([cli, "prune", lattice] + certificates +
                               ["--out", os.path.join(tmp, "c.json"), "--certificate", hybrid, "--json",
                                "--linear-solver", s]))
        # The checker on the hybrid certificate this solver produced (the last run's).
        walls = [run([checker, hybrid], parse=False)[0] for _ in range(check_repeat)]
        checks[s] = (med(walls), os.path.getsize(hybrid))


def m(s, f):
    """Median over the repeats of solver s of f(wall, cpu, json)."""
    return med([f(w, c, j) for w, c, j in runs[s]])


def row(name, f, fmt="{:.2f}", ratio=True):
    d, sp = m("dense", f), m("sparse", f)
    r = f"{sp / d:.2f}" if ratio and d else "—"
    return f"| {name} | {fmt.format(d)} | {fmt.format(sp)} | {r} |"


j0 = runs["dense"][0][2]
primitives = j0["primitives"]
lines = []
lines.append("# Benchmark: the lattice + controller hybrid analysis (`trailercert prune`)\n")
lines.append(f"Regenerate: `python3 tools/benchmarks/hybrid.py --build {a.build} --repeat {a.repeat}` "
             f"(medians of {a.repeat} run{'s' if a.repeat != 1 else ''} per linear solver; single-threaded: "
             "OPENBLAS_NUM_THREADS=1, OMP_NUM_THREADS=1).\n")
lines.append(f"Generated {datetime.date.today().isoformat()} on {platform.machine()}, {os.cpu_count()} cores "
             f"({cpu_model()}), {platform.platform()}.\n")
lines.append(f"What is measured: the default lattice (`{spec}` on `{vehicle}`, {primitives} primitives; built once, "
             f"{lattice_wall:.1f} s) is analysed as a hybrid system with the two shipped controller certificates "
             f"(`{certificates[0]}`, `{certificates[1]}`):\n")
lines.append("```\ntrailercert prune LATTICE " + " ".join(certificates) +
             " --out C.json --certificate H.json --json --linear-solver dense|sparse\n```\n")
lines.append(f"`prune` computes one transition map per primitive, bounds the joint spectral radius from below "
             "(cycles of the succession graph), tries the common and the graph Lyapunov LMIs on the unconstrained "
             "graph, then raises the minimum dwell (and, if needed, forbids successions) until a graph Lyapunov LMI "
             "is feasible; the decrease rate rho is found by bisection (one SDP per step), the hybrid certificate "
             "comes from one more SDP solve, and the certificate is checked before it is written. `dense` forms and "
             "factors the Schur complement as a dense matrix; `sparse` uses CHOLMOD's sparse Cholesky. "
             "Times are the ones `prune --json` reports (`seconds`, `constrained`), plus the wall and CPU "
             "(user + system) time of the whole process.\n")
lines.append("## Time [s]\n")
lines.append("| quantity | dense | sparse (CHOLMOD) | sparse / dense |\n|---|---|---|---|")
lines.append(row(f"transition maps ({primitives})", lambda w, c, j: j["seconds"]["transition_maps"]))
lines.append(row("graph-LMI solves in the bisection", lambda w, c, j: j["constrained"]["bisection_solves"], "{:.0f}", False))
lines.append(row("per graph-LMI solve (bisection_seconds / bisection_solves)",
                 lambda w, c, j: j["constrained"]["bisection_seconds"] / j["constrained"]["bisection_solves"]))
lines.append(row("bisection total", lambda w, c, j: j["constrained"]["bisection_seconds"]))
lines.append(row("certificate solve", lambda w, c, j: j["constrained"]["certificate_solve_seconds"]))
lines.append(row("rest of pruning (pruning total − bisection − certificate solve)",
                 lambda w, c, j: j["seconds"]["pruning"] - j["constrained"]["bisection_seconds"]
                 - j["constrained"]["certificate_solve_seconds"]))
lines.append(row("pruning total (`seconds.pruning`)", lambda w, c, j: j["seconds"]["pruning"]))
lines.append(row("prune total incl. in-process check and writing (`seconds.total`)", lambda w, c, j: j["seconds"]["total"]))
lines.append(row("whole process, wall", lambda w, c, j: w))
lines.append(row("whole process, CPU", lambda w, c, j: c))
lines.append("")
lines.append("## SDP size and result\n")
lines.append("| quantity | dense | sparse (CHOLMOD) |\n|---|---|---|")


def res(name, f):
    lines.append(f"| {name} | {f(runs['dense'][0][2])} | {f(runs['sparse'][0][2])} |")


res("sparse Schur complement used (`constrained.sparse_schur`)", lambda j: "yes" if j["constrained"]["sparse_schur"] else "no")
res("graph Lyapunov nodes (constrained)", lambda j: j["constrained"]["nodes"])
res("SDP of the certificate solve: blocks / variables", lambda j: f"{j['constrained']['sdp_blocks']} / {j['constrained']['sdp_variables']}")
res("min dwell", lambda j: j["constraints"]["min_dwell"])
res("forbidden successions", lambda j: len(j["constraints"]["forbidden_successions"]))
res("unconstrained: lower bound on rho", lambda j: f"{j['unconstrained']['lower_bound']:.6f}")
res("unconstrained: common Lyapunov rho", lambda j: f"{j['unconstrained']['common_lyapunov_rho']:.6f}")
res("unconstrained: graph Lyapunov rho", lambda j: f"{j['unconstrained']['graph_lyapunov_rho']:.6f}")
res("constrained: graph Lyapunov rho (bisection)", lambda j: f"{j['constrained']['graph_lyapunov_rho']:.6f}")
res("constrained: certificate rho", lambda j: f"{j['constrained']['certificate_rho']:.6f}")
res("in-process check: verdict", lambda j: ", ".join(c["verdict"] for c in j["check"]["certificates"]))
res("in-process check [ms]", lambda j: ", ".join(f"{c['seconds'] * 1e3:.1f}" for c in j["check"]["certificates"]))
lines.append(f"| `trailercert-check H.json`, whole process [ms], median of {check_repeat} | "
             f"{checks['dense'][0] * 1e3:.1f} | {checks['sparse'][0] * 1e3:.1f} |")
lines.append(f"| hybrid certificate size [KiB] | {checks['dense'][1] / 1024:.0f} | {checks['sparse'][1] / 1024:.0f} |")
lines.append("")
peak = max(loads)
note = (f"Load average (1 min) seen during the run: up to {peak:.1f}"
        + (" — measured while other work ran on the machine (the benchmark itself adds about 1); "
           "compare the wall and CPU rows." if peak > 1 else "."))
lines.append(note + " The transition maps (computed before any SDP) and `trailercert-check` do not depend on the "
             "linear solver, so the difference between their two columns is measurement noise.\n")
os.makedirs(os.path.dirname(a.out), exist_ok=True)
with open(a.out + ".tmp", "w") as f:
    f.write("\n".join(lines))
os.replace(a.out + ".tmp", a.out)
print("\n".join(lines))
