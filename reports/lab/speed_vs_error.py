#!/usr/bin/env python3
"""The table of reports/lab/speed_vs_error.sh: per test and setting, the cost of one test and
the measured properties, with the difference from the test's default setting paired over
the same seeds (mean and sample std of the seed-wise differences).

Usage: /usr/bin/python3 reports/lab/speed_vs_error.py OUTDIR > OUTDIR/speed_vs_error.md
Cost: particle-steps of one test (machine-independent; for the membrane biaxial test the
specimen and membrane discs times the confinement and loading steps) and its wall time on one
thread as measured (the study ran beside other jobs: compare particle-steps, not seconds).
Units: MPa and GPa for the rock, Pa for the sand, degrees for angles.
"""
import json
import math
import pathlib
import statistics
import sys

# test: (properties shown, scale, unit)
LAB = {
    'ucs': [('ucs', 1e-6, 'MPa'), ('youngs_modulus', 1e-9, 'GPa'), ('poisson_ratio', 1, '-')],
    'brazilian': [('tensile_strength', 1e-6, 'MPa')],
    'repose': [('repose_angle_deg', 1, 'deg')],
}


def fmt(x, digits=3):
    return '' if x is None or (isinstance(x, float) and math.isnan(x)) else f'{x:.{digits}g}'


def lab_setting(summary):
    """seed -> property -> value; cost per test."""
    values, steps, secs = {}, [], []
    for s in summary['seeds']:
        if s['status'] != 'ok':
            continue
        values[s['seed']] = {k: p['value'] for k, p in s['properties'].items()}
        steps.append(s['particles'] * s['steps'])
        secs.append(s['seconds'])
    return values, steps, secs, len(summary['seeds'])


def membrane_setting(summary):
    values, steps, secs = {}, [], []
    for t in summary['tests']:
        if t['termination'] != 'converged':
            continue
        p = t['confining_pressure']
        values.setdefault(t['seed'], {})[f'q_peak_{p:g}Pa'] = t['peak_deviator']
        discs = t['particles'] + t.get('membrane_discs', 0)
        steps.append(discs * (t['confinement_steps'] + t['loading_steps']))
        secs.append(t['wall_time_s'])
    for b in summary['by_seed']:
        e = b.get('envelope', {})
        if b['seed'] in values and e.get('status') == 'success':
            values[b['seed']]['friction_angle_deg'] = e['friction_angle_deg']
            values[b['seed']]['cohesion'] = e['cohesion']
    return values, steps, secs, len(summary['tests'])


def main():
    out = pathlib.Path(sys.argv[1])
    rows = {}
    for d in sorted(out.iterdir()):
        f = d / 'summary.json'
        if not f.exists():
            continue
        test, setting = d.name.split('_', 1)
        s = json.loads(f.read_text())
        rows.setdefault(test, {})[setting] = membrane_setting(s) if test.startswith('membrane') else lab_setting(s)
    for test in ('ucs', 'brazilian', 'membrane', 'repose'):
        if test not in rows or 'default' not in rows[test]:
            continue
        settings = rows[test]
        if test.startswith('membrane'):
            keys = {k for v in settings['default'][0].values() for k in v}
            props = [(k, 1, 'Pa') for k in sorted(keys) if k.startswith('q_peak')]
            props += [('friction_angle_deg', 1, 'deg'), ('cohesion', 1, 'Pa')]
        else:
            props = LAB[test]
        print(f'### {test}\n')
        head = '| setting | tests ok | particle-steps / test | s / test (measured) | ' + ' | '.join(
            f'{k} [{u}] mean (std) | d vs default' for k, _, u in props) + ' |'
        print(head)
        print('|' + '---|' * (4 + 2 * len(props)))
        base = settings['default'][0]
        order = ['default'] + sorted(k for k in settings if k != 'default')
        for name in order:
            values, steps, secs, n = settings[name]
            cells = [name, f'{len(steps)}/{n}', fmt(statistics.mean(steps)) if steps else '',
                     fmt(statistics.mean(secs)) if secs else '']
            for k, scale, _ in props:
                v = [values[s][k] * scale for s in values if k in values[s]]
                m = statistics.mean(v) if v else math.nan
                sd = statistics.stdev(v) if len(v) > 1 else math.nan
                cells.append(f'{fmt(m, 4)} ({fmt(sd, 2)})' if v else '')
                diffs = [values[s][k] * scale - base[s][k] * scale for s in values
                         if k in values[s] and s in base and k in base[s]]
                if name == 'default' or not diffs:
                    cells.append('')
                else:
                    dm = statistics.mean(diffs)
                    ds = statistics.stdev(diffs) if len(diffs) > 1 else math.nan
                    cells.append(f'{dm:+.3g} ({fmt(ds, 2)}, {len(diffs)} seeds)')
            print('| ' + ' | '.join(cells) + ' |')
        print()


if __name__ == '__main__':
    main()
