#!/usr/bin/env python3
"""The table of reports/biaxial/envelope_runs.sh: per variant the envelope (pooled over the
seeds, with the per-seed values), the mean peak deviator at each pressure, and what the
curves say about the fabric and the bonds at the start of the loading and at the peak.

Usage: /usr/bin/python3 reports/biaxial/envelope_table.py OUTDIR [--reference bonded]
(OUTDIR of envelope_runs.sh, with its curves: results/runs/envelope keeps only the summaries)
Reads OUTDIR/<variant>/summary.json and OUTDIR/<variant>/curves/seed<N>_<p>MPa.csv; writes
the Markdown table to stdout. Units: MPa, deg; packing = disc area / box area at the start of
the loading (the specimen's disc area from its compaction packing and box).
"""
import argparse
import csv
import json
import math
import pathlib
import statistics


def curve(path):
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith('#'))]
    head = rows[0]
    return [dict(zip(head, map(float, r))) for r in rows[1:]]


def variant(folder):
    s = json.loads((folder / 'summary.json').read_text())
    disc_area = {b['seed']: b['specimen']['packing'] * b['specimen']['width_m'] * b['specimen']['height_m']
                 for b in s['by_seed']}
    particles = {}
    by_p = {}
    for t in s['tests']:
        p = t['confining_pressure'] * 1e-6
        rows = curve(folder / t['curve'])
        first = rows[0]
        peak = max(rows, key=lambda r: r['deviator[Pa]'])
        created = t['bonds_created']
        particles[t['seed']] = t['particles']
        e = by_p.setdefault(p, {'peak': [], 'packing': [], 'intact0': [], 'broken_at_peak': [],
                                'strain': [], 'ok': 0, 'n': 0})
        e['n'] += 1
        if t['termination'] == 'converged':
            e['ok'] += 1
        e['peak'].append(t['peak_deviator'] * 1e-6)
        e['strain'].append(t['axial_strain_at_peak'])
        e['packing'].append(disc_area[t['seed']] / (first['width[m]'] * first['height[m]']))
        if created > 0:
            e['intact0'].append(first['bonds_intact[-]'] / created)
            e['broken_at_peak'].append(1.0 - peak['bonds_intact[-]'] / created)
    env = s['envelope']
    per_seed = [(b['envelope'].get('cohesion', math.nan) * 1e-6, b['envelope'].get('friction_angle_deg', math.nan))
                for b in s['by_seed']]
    bonds = [t['bonds_created'] / t['particles'] for t in s['tests']]
    return {'c': env.get('cohesion', math.nan) * 1e-6, 'phi': env.get('friction_angle_deg', math.nan),
            'per_seed': per_seed, 'by_p': by_p, 'bonds_per_particle': statistics.mean(bonds)}


def mean(v):
    return statistics.mean(v) if v else math.nan


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('outdir', type=pathlib.Path)
    ap.add_argument('--reference', default='bonded')
    a = ap.parse_args()
    vs = {d.name: variant(d) for d in sorted(a.outdir.iterdir()) if (d / 'summary.json').exists()}
    ref = vs[a.reference]
    pressures = sorted(ref['by_p'])
    print('| variant | c [MPa] | phi [deg] | per seed c / phi | ' +
          ' | '.join(f'q peak {p:g} MPa' for p in pressures) + ' | converged | bonds / particle |')
    print('|' + '---|' * (5 + len(pressures) + 1))
    for name, v in vs.items():
        peaks = ' | '.join(f"{mean(v['by_p'][p]['peak']):.1f}" if p in v['by_p'] else '' for p in pressures)
        ok = sum(e['ok'] for e in v['by_p'].values())
        n = sum(e['n'] for e in v['by_p'].values())
        seeds = '; '.join(f'{c:.2f} / {f:.2f}' for c, f in v['per_seed'])
        print(f"| {name} | {v['c']:.2f} | {v['phi']:.2f} | {seeds} | {peaks} | {ok}/{n} | {v['bonds_per_particle']:.2f} |")
    print()
    print('Start of the loading and peak, mean over the seeds: packing (disc area / box area) at the start '
          'of the loading, intact bonds then (of those created), bonds broken at the peak, axial strain at the peak.')
    print()
    print('| variant | sigma_3 [MPa] | packing at loading | intact at loading | broken at peak | eps_a at peak | '
          'q peak / reference |')
    print('|---|---|---|---|---|---|---|')
    for name, v in vs.items():
        for p in (pressures[0], pressures[-1]):
            e = v['by_p'].get(p)
            if not e:
                continue
            r = mean(e['peak']) / mean(ref['by_p'][p]['peak'])
            intact = f"{mean(e['intact0']):.3f}" if e['intact0'] else '-'
            broken = f"{mean(e['broken_at_peak']):.3f}" if e['broken_at_peak'] else '-'
            print(f"| {name} | {p:g} | {mean(e['packing']):.4f} | {intact} | {broken} | {mean(e['strain']):.3f} | {r:.3f} |")


if __name__ == '__main__':
    main()
