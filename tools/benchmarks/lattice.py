#!/usr/bin/env python3
"""Benchmark of the lattice module on the default vehicle and lattice; also draws the pictures
of docs/lattice.md.

Builds lattices/specs/default.yaml without a cache (--repeat times), records the wall time, the
Ipopt runs and iterations; plans the three scenarios of lattices/scenarios/ (--repeat times
each) and records the A* search time and the heuristic-table time.  Writes
docs/benchmarks/lattice.md, docs/lattice-primitives.svg and docs/lattice-<scenario>.svg.
Usage: python3 tools/benchmarks/lattice.py --build build [--repeat 5]
"""
import argparse, json, os, statistics, subprocess, tempfile, time

ap = argparse.ArgumentParser()
ap.add_argument("--build", default="build")
ap.add_argument("--repeat", type=int, default=5)
ap.add_argument("--out", default="docs/benchmarks/lattice.md")
ap.add_argument("--docs", default="docs")
a = ap.parse_args()
cli = os.path.join(a.build, "tools", "trailercert")
vehicle = "models/vehicles/truck-dolly-trailer.yaml"
spec = "lattices/specs/default.yaml"
scenarios = ["parking", "two-point-turn", "t-turn"]
env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")


def run(cmd):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({p.returncode}):\n{p.stderr}")
    return wall, json.loads(p.stdout)


cpus = os.cpu_count()
with tempfile.TemporaryDirectory() as tmp:
    lattice = os.path.join(tmp, "default.json")
    builds = []
    for i in range(a.repeat):
        builds.append(run([cli, "lattice", "build", vehicle, spec, "--out", lattice, "--json",
                           "--svg", os.path.join(a.docs, "lattice-primitives.svg")]))
    with tempfile.TemporaryDirectory() as cache:
        again = os.path.join(tmp, "cached.json")
        run([cli, "lattice", "build", vehicle, spec, "--out", again, "--cache", cache, "--json"])
        cached = run([cli, "lattice", "build", vehicle, spec, "--out", again, "--cache", cache, "--json"])
    lat = json.load(open(lattice))
    solved = [p for p in lat["primitives"] if p["origin"] == "solved"]
    plans = {}
    for s in scenarios:
        runs = []
        for i in range(a.repeat):
            out = os.path.join(tmp, s + ".json")
            runs.append(run([cli, "lattice", "plan", lattice, f"lattices/scenarios/{s}.json", "--out", out,
                             "--svg", os.path.join(a.docs, f"lattice-{s}.svg"), "--json"]))
        plans[s] = runs

b0 = builds[0][1]
med = statistics.median
lines = []
lines.append("# Benchmark: the lattice module on the default vehicle\n")
lines.append(f"Regenerate: `python3 tools/benchmarks/lattice.py --build build --repeat {a.repeat}` "
             f"(medians of {a.repeat} runs; a {cpus}-core machine; the generator and the planner run on one thread).\n")
lines.append("## Primitive generation (`trailercert lattice build`, no cache)\n")
lines.append("| quantity | value |\n|---|---|")
lines.append(f"| primitives in the lattice | {b0['primitives']} ({b0['forward']} forward, {b0['primitives'] - b0['forward']} backward by time reversal) |")
lines.append(f"| primitives before reduction (eta = {lat['spec']['reduction_factor']}) | {b0['before_reduction']} |")
lines.append(f"| maneuvers solved (one per symmetry class) | {b0['maneuvers_solved']} |")
lines.append(f"| Ipopt runs (free-end runs included) | {b0['ipopt_runs']} |")
lines.append(f"| Ipopt iterations: total / max per run | {b0['ipopt_iterations_total']} / {b0['ipopt_iterations_max']} |")
lines.append(f"| Ipopt iterations per solved maneuver (final run): median / max | "
             f"{med([p['iterations'] for p in solved]):.0f} / {max(p['iterations'] for p in solved)} |")
lines.append(f"| wall time of the build [s], median | {med([w for w, _ in builds]):.2f} |")
lines.append(f"| of which in Ipopt [s], median | {med([j['seconds_solving'] for _, j in builds]):.2f} |")
lines.append(f"| rebuild from the cache [s] (Ipopt runs: {cached[1]['ipopt_runs']}, hits: {cached[1]['cache_hits']}) | {cached[0]:.2f} |")
lines.append(f"| max endpoint error after RK4 re-integration | {b0['max_endpoint_error']:.2e} |")
lines.append("")
lines.append("## Planning (`trailercert lattice plan`, A* with the free-space heuristic table)\n")
lines.append("| scenario | primitives | direction changes | cost | expansions | A* search CPU [ms] | A* search wall [ms] | heuristic table [ms] | CLI wall [ms] |")
lines.append("|---|---|---|---|---|---|---|---|---|")
searches = []
for s in scenarios:
    runs = plans[s]
    j = runs[0][1]
    search = med([r[1]["cpu_seconds"] for r in runs]) * 1e3
    searches.append(search)
    lines.append(f"| {s} | {len(j['primitives'])} | {j['direction_changes']} | {j['cost']:.1f} | {j['expansions']} | "
                 f"{search:.1f} | {med([r[1]['seconds'] for r in runs]) * 1e3:.1f} | {med([r[1]['seconds_heuristic_table'] for r in runs]) * 1e3:.1f} | "
                 f"{med([r[0] for r in runs]) * 1e3:.0f} |")
lines.append("")
lines.append(f"Median A* search CPU time over the three scenarios: {med(searches):.1f} ms (target: under 50 ms). "
             "CPU time (std::clock) is reported beside the wall clock because the 2-core machine may be shared; "
             f"load average at the end of the run: {os.getloadavg()[0]:.1f}. "
             "The CLI wall time also includes reading the lattice JSON and computing the heuristic table, "
             "which a long-running planner does once.\n")
os.makedirs(os.path.dirname(a.out), exist_ok=True)
with open(a.out + ".tmp", "w") as f:
    f.write("\n".join(lines))
os.replace(a.out + ".tmp", a.out)
print("\n".join(lines))
