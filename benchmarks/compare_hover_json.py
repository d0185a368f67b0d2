#!/usr/bin/env python3
"""Compare two `hover-after-failure --json` outputs (before / after a change of the library):
verdicts, existence flags, fragility and decided_by identical; every field whose name holds
'margin' (N), min_yaw_damping and bracket_below within 1e-6; solver statistics (time, iterations,
starts, messages) and reasons ignored; other numeric differences (thrusts, rates, directions)
beyond 1e-6 relative listed as information with -v. Exit 1 on a failure.

    benchmarks/compare_hover_json.py before.json after.json [-v]
"""
import json, sys, math
A = json.load(open(sys.argv[1])); B = json.load(open(sys.argv[2]))
TOL = 1e-6
fails = []; info = []; nmargins = [0]; maxdiff = [0.0]
SKIP = {'time_ms', 'iterations', 'starts', 'converged', 'message', 'disagreement_N',
        'reason', 'verdict_reason', 'min_yaw_damping_N_m_s_reason', 'yaw_damping_sweep_reason'}
def walk(a, b, path):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k in SKIP or k.endswith('_reason'):
                continue
            if k not in a or k not in b:
                fails.append(f'{path}/{k}: present in one only'); continue
            walk(a[k], b[k], path + '/' + k)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            (fails if 'margin' in path or 'sweep' in path else info).append(f'{path}: length {len(a)} vs {len(b)}'); return
        for i, (x, y) in enumerate(zip(a, b)):
            walk(x, y, f'{path}[{i}]')
    else:
        key = path.rsplit('/', 1)[-1]
        is_margin = 'margin' in key or key.startswith('min_yaw_damping') or key == 'bracket_below_N_m_s'
        if isinstance(a, bool) or isinstance(b, bool) or isinstance(a, str) or a is None or b is None:
            if a != b:
                (fails if (is_margin or key in ('verdict', 'exists', 'hover', 'fragile', 'fault_tolerant', 'analysed', 'status', 'decided_by', 'agree', 'lost_at_found')) else info).append(f'{path}: {a!r} vs {b!r}')
            return
        d = abs(a - b)
        if is_margin:
            nmargins[0] += 1; maxdiff[0] = max(maxdiff[0], d)
            if d > TOL: fails.append(f'{path}: {a!r} vs {b!r} (diff {d:.3g})')
        elif d > TOL * max(1.0, abs(a)):
            info.append(f'{path}: {a!r} vs {b!r}')
walk(A, B, '')
va = [c['verdict'] for c in A['cases']]; vb = [c['verdict'] for c in B['cases']]
print(f'{sys.argv[2]}: {len(va)} cases, verdicts identical: {va == vb}; {nmargins[0]} margins compared, max |diff| = {maxdiff[0]:.3g} N; {len(fails)} failures, {len(info)} other differences (info)')
for f in fails[:40]: print('  FAIL', f)
if '-v' in sys.argv:
    for f in info[:40]: print('  info', f)
sys.exit(1 if fails else 0)
