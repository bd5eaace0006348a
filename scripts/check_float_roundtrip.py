#!/usr/bin/python3
"""Scans GCC's vectorizer dumps for a vector double->float->double conversion pair, the shape
GCC 12.2 folds into a copy (docs/architecture.md, "Compiler notes"). Recompiles the translation
units of BUILD/compile_commands.json under the given source prefixes (default lib/ planners/
worlds/) with -fdump-tree-slp1 and -fdump-tree-vect into a temporary folder; prints each pair
found (function and statements) and exits 1 if any.

  scripts/check_float_roundtrip.py build [lib/ planners/ worlds/ tests/lidar/]"""
import json, os, re, shlex, subprocess, sys, tempfile

build = sys.argv[1] if len(sys.argv) > 1 else "build"
prefixes = tuple(sys.argv[2:]) or ("lib/", "planners/", "worlds/")
root = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
to_float = re.compile(r"^\s*(\S+) = \(vector\(\d+\) float\) (\S+);")
to_double = re.compile(r"^\s*(\S+) = \(vector\(\d+\) double\) (\S+);")
hits = scanned = 0
with tempfile.TemporaryDirectory() as out:
    for e in json.load(open(os.path.join(build, "compile_commands.json"))):
        rel = os.path.relpath(e["file"], root)
        if not rel.startswith(prefixes) or not rel.endswith(".cpp"):
            continue
        args = shlex.split(e["command"])
        args[args.index("-o") + 1] = os.devnull
        tag = os.path.join(out, rel.replace("/", "_"))
        args += [f"-fdump-tree-slp1={tag}.slp1", f"-fdump-tree-vect={tag}.vect"]
        if subprocess.run(args, cwd=e["directory"]).returncode != 0:
            sys.exit(f"{rel}: does not compile")
        scanned += 1
        for dump in (tag + ".slp1", tag + ".vect"):
            if not os.path.exists(dump):
                continue
            func, floats = None, {}
            for line in open(dump, errors="replace"):
                if line[:1] not in (" ", ";", "{", "}", "\n") and "(" in line:
                    func, floats = line.strip(), {}
                m = to_float.match(line)
                if m:
                    floats[m.group(1)] = line.strip()
                m = to_double.match(line)
                if m and m.group(2) in floats:
                    hits += 1
                    print(f"{rel}: {func}\n    {floats[m.group(2)]}\n    {line.strip()}")
print(f"{scanned} translation units, {hits} double->float->double vector pairs")
sys.exit(1 if hits else 0)
