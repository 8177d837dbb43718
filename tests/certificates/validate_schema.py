#!/usr/bin/python3
"""The JSON Schema of the certificate format (docs/certificate.schema.json) accepts every shipped
certificate and rejects structural mutants.  Usage: validate_schema.py SCHEMA EXAMPLES_DIR"""
import copy, glob, json, sys

import jsonschema

schema = json.load(open(sys.argv[1]))
jsonschema.Draft202012Validator.check_schema(schema)
validator = jsonschema.Draft202012Validator(schema)
examples = sorted(glob.glob(sys.argv[2] + "/*.json"))
assert len(examples) >= 4, examples
for path in examples:
    errors = list(validator.iter_errors(json.load(open(path))))
    assert not errors, (path, errors[0].message)

base = json.load(open(examples[0]))
def mutant(change):
    d = copy.deepcopy(base)
    change(d)
    return d
mutants = {
    "missing margins": lambda d: d.pop("margins"),
    "plain number in P": lambda d: d["lyapunov"]["P"][0].__setitem__(0, 1.5),
    "decimal string": lambda d: d.__setitem__("decay_rate", "0.01"),
    "NaN string": lambda d: d.__setitem__("decay_rate", "NaN"),
    "version 2": lambda d: d.__setitem__("format_version", 2),
    "bad direction": lambda d: d.__setitem__("direction", "sideways"),
    "no vertices": lambda d: d["ldi"].__setitem__("vertices", []),
    "wrong model": lambda d: d["model"].__setitem__("id", "other"),
}
for name, change in mutants.items():
    assert list(validator.iter_errors(mutant(change))), "schema accepted: " + name
print("schema: %d certificates valid, %d mutants rejected" % (len(examples), len(mutants)))
