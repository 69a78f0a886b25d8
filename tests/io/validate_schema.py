#!/usr/bin/env python3
# Validates JSON documents against a JSON Schema (draft 2020-12) with python3-jsonschema, for
# tests/io/preset_schema_test.cpp: argv[1] the schema, argv[2] a manifest (one document path a
# line). Prints one tab-separated line per document: "valid PATH", "invalid PATH MESSAGE" or
# "unparsed PATH MESSAGE" (Python's json could not read it). Exit 2 when the schema itself is bad.
import json
import sys

import jsonschema

with open(sys.argv[1], encoding="utf-8") as f:
    schema = json.load(f)
try:
    jsonschema.Draft202012Validator.check_schema(schema)
except jsonschema.exceptions.SchemaError as e:
    print(f"schema\t{sys.argv[1]}\t{e.message}")
    sys.exit(2)
validator = jsonschema.Draft202012Validator(schema)
with open(sys.argv[2], encoding="utf-8") as f:
    paths = f.read().splitlines()
for path in paths:
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
    except (ValueError, RecursionError) as e:
        print(f"unparsed\t{path}\t{type(e).__name__}: {str(e)[:80]}")
        continue
    error = jsonschema.exceptions.best_match(validator.iter_errors(doc))
    if error is None:
        print(f"valid\t{path}")
    else:
        where = "/" + "/".join(str(p) for p in error.absolute_path)
        print(f"invalid\t{path}\t{where}: {error.message[:120]}")
