#!/usr/bin/env python3
"""Compare two JSON files (e.g. README command 1 outputs before/after a change): list keys added or
removed and numbers differing beyond rel 1e-12. Usage: scripts/golden_diff.py OLD.json NEW.json"""
import json, sys, math
def walk(a, b, path, out, tol):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in b: out.append(f"removed {path}/{k}")
            elif k not in a: out.append(f"added   {path}/{k} = {json.dumps(b[k])[:80]}")
            else: walk(a[k], b[k], f"{path}/{k}", out, tol)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b): out.append(f"length  {path}: {len(a)} -> {len(b)}"); return
        for i, (x, y) in enumerate(zip(a, b)): walk(x, y, f"{path}[{i}]", out, tol)
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        if a != b:
            rel = abs(a - b) / max(abs(a), abs(b), 1e-300)
            out.append(("ulp     " if rel <= tol else "CHANGED ") + f"{path}: {a!r} -> {b!r} (rel {rel:.1e})")
    elif a != b:
        out.append(f"CHANGED {path}: {json.dumps(a)[:80]} -> {json.dumps(b)[:80]}")
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
out = []; walk(a, b, "", out, 1e-12)
ulps = [o for o in out if o.startswith("ulp")]
for o in out:
    if not o.startswith("ulp"): print(o)
print(f"{len(ulps)} numbers differ only at round-off (rel <= 1e-12)" + (f", largest: {max(ulps, key=lambda s: float(s.rsplit('rel ',1)[1][:-1]))}" if ulps else ""))
