#!/usr/bin/env python3
"""End-to-end benchmark of `trailercert certify` on the default vehicle, pinned to one core.

Writes docs/benchmarks/certify.md with the split between global optimization (NLopt), the
interval proof, LQ, the SDP, the simulation and the independent check, median of --repeat runs per direction.
Usage: python3 tools/benchmarks/certify.py --build build [--repeat 5]
"""
import argparse, json, os, statistics, subprocess, tempfile, time

ap = argparse.ArgumentParser()
ap.add_argument("--build", default="build")
ap.add_argument("--repeat", type=int, default=5)
ap.add_argument("--out", default="docs/benchmarks/certify.md")
a = ap.parse_args()
cli = os.path.join(a.build, "tools", "trailercert")
vehicle = "models/vehicles/truck-dolly-trailer.yaml"
env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
keys = ["global_optimization", "interval_proof", "lq", "sdp", "margins", "simulation", "check"]
rows = []
for direction in ["backward", "forward"]:
    for simulate in [True, False]:
        samples = []
        for _ in range(a.repeat):
            with tempfile.TemporaryDirectory() as out:
                cmd = ["taskset", "-c", "0", cli, "certify", vehicle, "--direction", direction, "--json", "--out", out]
                if not simulate:
                    cmd.append("--no-simulate")
                t0 = time.perf_counter()
                p = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
                wall = time.perf_counter() - t0
                j = json.loads(p.stdout)
                samples.append((wall, j))
        med = lambda f: statistics.median(f(s) for s in samples)
        rows.append([direction, "yes" if simulate else "no", f"{med(lambda s: s[0]):.3f}"] +
                    [f"{med(lambda s: s[1]['timings'][k]):.3f}" for k in keys] +
                    [str(samples[0][1]["vertices"]), str(samples[0][1]["proof_boxes"])])
with open(a.out + ".tmp", "w") as f:
    f.write("# Benchmark: `trailercert certify` on the default vehicle\n\n")
    f.write("Regenerate: `python3 tools/benchmarks/certify.py --build build --repeat %d` "
            "(one core via taskset, medians of %d runs, seconds).\n"
            "Target: under 1 s end to end on one core.\n\n" % (a.repeat, a.repeat))
    head = ["direction", "simulation", "whole process", "global opt.", "interval proof", "LQ", "SDP", "margins",
            "simulation", "check", "vertices", "proof boxes"]
    f.write("| " + " | ".join(head) + " |\n|" + "---|" * len(head) + "\n")
    for r in rows:
        f.write("| " + " | ".join(r) + " |\n")
os.replace(a.out + ".tmp", a.out)
print(open(a.out).read())
