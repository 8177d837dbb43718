#!/usr/bin/env python3
"""Benchmark of the independent checker on the shipped certificates, pinned to one core.

Writes docs/benchmarks/check.md: per certificate its size, vertices and boxes, the median wall
time of the whole `trailercert-check` process and the checker's own time (parse + all claims),
and the checker's size in lines.  Usage: python3 tools/benchmarks/check.py --build build [--repeat 11]
"""
import argparse, glob, json, os, statistics, subprocess, time

ap = argparse.ArgumentParser()
ap.add_argument("--build", default="build")
ap.add_argument("--repeat", type=int, default=11)
ap.add_argument("--out", default="docs/benchmarks/check.md")
a = ap.parse_args()
checker = os.path.join(a.build, "tools", "trailercert-check")
rows = []
for path in sorted(glob.glob("certificates/examples/*.json")):
    walls, own = [], []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        p = subprocess.run(["taskset", "-c", "0", checker, "--json", path], capture_output=True, text=True, check=True)
        walls.append(time.perf_counter() - t0)
        j = json.loads(p.stdout)["certificates"][0]
        own.append(j["seconds"])
    rows.append([os.path.basename(path), f"{os.path.getsize(path) / 1024:.0f}", str(j["vertices"]), str(j["boxes"]),
                 f"{statistics.median(walls) * 1000:.1f}", f"{statistics.median(own) * 1000:.1f}", j["verdict"]])

def lines(patterns):
    files = sorted(f for p in patterns for f in glob.glob(p))
    return sum(sum(1 for _ in open(f)) for f in files), files

own_lines, own_files = lines(["certificates/format/include/trailercert/*.hpp", "certificates/format/src/*",
                              "certificates/check/include/trailercert/*.hpp", "certificates/check/src/*",
                              "tools/trailercert/check_c*", "tools/trailercert-check/*.cpp"])
model_lines, model_files = lines(["models/include/trailercert/models/interval.hpp", "models/src/interval.cpp",
                                  "models/include/trailercert/models/dual.hpp",
                                  "models/include/trailercert/models/parameter_set.hpp", "models/src/parameter_set.cpp",
                                  "models/include/trailercert/models/path_error.hpp",
                                  "models/include/trailercert/models/kinematics.hpp", "models/src/vehicle.cpp"])
with open(a.out + ".tmp", "w") as f:
    f.write("# Benchmark: the independent checker\n\n")
    f.write("Regenerate: `python3 tools/benchmarks/check.py --build build --repeat %d` (one core via taskset, "
            "medians of %d runs). Target: under 100 ms on the default vehicle's certificate "
            "(truck-dolly-trailer-backward.json).\n\n" % (a.repeat, a.repeat))
    head = ["certificate", "KiB", "vertices", "boxes", "process [ms]", "checker [ms]", "verdict"]
    f.write("| " + " | ".join(head) + " |\n|" + "---|" * len(head) + "\n")
    for r in rows:
        f.write("| " + " | ".join(r) + " |\n")
    f.write("\n'process' is the whole `trailercert-check --json FILE` run (start-up, reading, output); 'checker' is "
            "the time `check_certificate` reports: strict JSON parsing, decoding every exact number, and all six "
            "claims.\n\n")
    f.write("## Size\n\nThe checker's own code (format library, checker library, command line): **%d lines** "
            "(target: under 1,500) in %s.\n\n" % (own_lines, ", ".join("`%s`" % x for x in own_files)))
    f.write("It shares with the producer only the model expressions and interval arithmetic it must evaluate "
            "(%d lines: %s) — no synthesis, no verify, no NLopt, no SDP solver "
            "(tests/certificates checks the standalone binary's link line).\n" % (model_lines, ", ".join("`%s`" % x for x in model_files)))
os.replace(a.out + ".tmp", a.out)
print(open(a.out).read())
