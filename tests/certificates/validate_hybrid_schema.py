#!/usr/bin/python3
"""The JSON Schema (docs/certificate.schema.json) accepts a hybrid certificate and rejects its
structural mutants, and an ordinary certificate relabelled as hybrid.  Usage:
validate_hybrid_schema.py SCHEMA EXAMPLES_DIR"""
import copy, glob, json, sys

import jsonschema

schema = json.load(open(sys.argv[1]))
validator = jsonschema.Draft202012Validator(schema)
phi = [["0x1.3333333333333p-2", "2"], ["0", "0x1.3333333333333p-2"]]
base = {
    "format": "trailercert-hybrid-certificate", "format_version": 1,
    "tool": {"name": "trailercert", "version": "0"}, "vehicle": {"name": "truck"},
    "lattice": {"source": "lattice.json", "fingerprint": "0", "primitives": 2}, "controllers": [],
    "states": 2,
    "modes": [{"id": 1, "direction": "forward", "start_vertex": 0, "end_vertex": 0, "class": 0,
               "length": "0x1p+1", "Phi": phi, "radius": "0x1p-40"},
              {"id": 2, "direction": "backward", "start_vertex": 0, "end_vertex": 0, "class": 1,
               "length": "2", "Phi": [list(r) for r in zip(*phi)], "radius": "1/1000000"}],
    "classes": ["forward", "backward"],
    "constraints": {"allowed_primitives": [1, 2], "forbidden_successions": [[1, 2]], "min_dwell": 0},
    "lyapunov": {"rho": "9/10", "margin_P": "1/2", "margin_edges": "0x1p-8",
                 "nodes": [{"class": 0, "run": 1, "P": [["1", "0"], ["0", "16"]]},
                           {"class": 1, "run": 1, "P": [["160", "0"], ["0", "10"]]}]},
    "analysis": {"edges": 3},
}
errors = list(validator.iter_errors(base))
assert not errors, errors[0].message

def mutant(change):
    d = copy.deepcopy(base)
    change(d)
    return d
mutants = {
    "version 2": lambda d: d.__setitem__("format_version", 2),
    "no modes": lambda d: d.__setitem__("modes", []),
    "states 13": lambda d: d.__setitem__("states", 13),
    "plain number in Phi": lambda d: d["modes"][0]["Phi"][0].__setitem__(0, 0.3),
    "decimal radius": lambda d: d["modes"][0].__setitem__("radius", "0.1"),
    "negative radius": lambda d: d["modes"][0].__setitem__("radius", "-1/10"),
    "bad direction": lambda d: d["modes"][1].__setitem__("direction", "sideways"),
    "negative id": lambda d: d["modes"][1].__setitem__("id", -2),
    "missing lyapunov": lambda d: d.pop("lyapunov"),
    "run 0": lambda d: d["lyapunov"]["nodes"][0].__setitem__("run", 0),
    "min_dwell 1001": lambda d: d["constraints"].__setitem__("min_dwell", 1001),
    "repeated allowed id": lambda d: d["constraints"]["allowed_primitives"].append(1),
    "forbidden triple": lambda d: d["constraints"]["forbidden_successions"].append([1, 2, 1]),
    "no vehicle name": lambda d: d.__setitem__("vehicle", {}),
}
for name, change in mutants.items():
    assert list(validator.iter_errors(mutant(change))), "schema accepted: " + name
ordinary = json.load(open(sorted(glob.glob(sys.argv[2] + "/*.json"))[0]))
ordinary["format"] = "trailercert-hybrid-certificate"
assert list(validator.iter_errors(ordinary)), "schema accepted an ordinary certificate labelled hybrid"
print("hybrid schema: 1 certificate valid, %d mutants rejected" % (len(mutants) + 1))
