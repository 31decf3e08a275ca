#!/usr/bin/env python3
"""Aggregate the members of a single-layer ensemble (ensemble.sh) into per-cell fractions.

    /usr/bin/python3 ensemble.py OUT [OUT ...] [--members-from FILE ...] [--out FILE] [--json FILE]
                                 [--md FILE]

Each OUT (several: ensemble.sh runs whose cells are aggregated together, e.g. one per layer
library; a cell's member found in two of them is an error) holds one folder per cell, fss<FSS>_fsk<FSK>/, with one folder per member, m<i>/, in which
member.json (how ensemble.sh perturbed it) and run/summary.json (weft-post single-layer) lie.
A member folder without member.json has not finished (ensemble.sh writes it after run.sh
succeeded) and is listed as pending, not counted. Writes the aggregate as JSON to --out and
--json (both optional) and the Markdown tables to --md, and prints the tables.

Per cell: the fraction of members that break 0, 1, 2, 3, 4, 5+ yarns (weft-post's count of the
quarter model, the study's Fig. 14 count), the sequences and how often each came, ti / tp
(first and last break, us) over the members that broke at least one yarn, the perforated
fraction, the bullet's velocity at the end and the energy balance (glstat's total / initial
ratio, its worst departure from 1, and the absorbed energy). With more than one FSs or FSk, the
Markdown also has the map: the members' counts per FSs x FSk. --members-from adds the members
of an earlier aggregate (its "members"), e.g. a cell run before whose member folders are gone;
a member also found in an OUT must agree with it (count, sequence, ti, tp, velocity at the end)
and is then taken once, from the OUT. Standard library only, so the bookkeeping test
(tests/tools/test_ensemble.py) runs anywhere.
"""
import argparse
import collections
import json
import os
import re
import statistics
import sys

BINS = ['0', '1', '2', '3', '4', '5+']


class EnsembleError(Exception):
    pass


def bin_of(count):
    if not isinstance(count, int) or isinstance(count, bool) or count < 0:
        raise EnsembleError(f'broken-yarn count {count!r} is not a non-negative integer')
    return BINS[min(count, 5)]


def member_record(meta, summary, where):
    """One member's figures from its member.json (meta) and summary.json."""
    for k in ('fss', 'fsk', 'member', 'vz'):
        if k not in meta:
            raise EnsembleError(f'{where}: member.json has no "{k}"')
    by = summary.get('broken_yarns')
    if not isinstance(by, dict) or 'count' not in by:
        raise EnsembleError(f'{where}: summary.json has no broken_yarns.count')
    if 'fsk' in summary and abs(float(summary['fsk']) - float(meta['fsk'])) > 1e-12:
        raise EnsembleError(f'{where}: summary.json says FSk {summary["fsk"]}, member.json {meta["fsk"]}')
    count = by['count']
    bin_of(count)
    if count > 0 and (summary.get('ti') is None or summary.get('tp') is None):
        raise EnsembleError(f'{where}: {count} yarns broken but ti / tp missing')
    us = lambda t: None if t is None else t * 1e6
    mm = lambda z: None if z is None else z * 1e3
    en = summary.get('energy') if isinstance(summary.get('energy'), dict) else {}
    lo, hi = en.get('energy_ratio_min'), en.get('energy_ratio_max')
    # The energy error as LS-DYNA analysts read glstat: the worst |total / initial - 1| over the run.
    err = None if lo is None or hi is None else max(abs(lo - 1.0), abs(hi - 1.0))
    return {
        'fss': float(meta['fss']), 'fsk': float(meta['fsk']), 'member': int(meta['member']),
        'rel': meta.get('rel'), 'vz': float(meta['vz']),
        'broken': count, 'sequence': by.get('sequence', '') or '(none)',
        'ti_us': us(summary.get('ti')), 'tp_us': us(summary.get('tp')),
        't_first_erosion_us': us(summary.get('t_first_yarn_erosion')),
        'perforated': bool(summary.get('perforated')),
        't_through_us': us(summary.get('t_through')),
        'v_end': summary.get('residual_velocity'),
        'eroded_yarn_elements': summary.get('eroded_yarn_elements'),
        'zi_mm': mm(summary.get('zi')), 'zp_mm': mm(summary.get('zp')),
        'energy_ratio_min': lo, 'energy_ratio_max': hi, 'energy_error': err,
        'absorbed_J': en.get('absorbed'),
    }


def stats(xs):
    if not xs:
        return None
    return {'n': len(xs), 'min': min(xs), 'median': statistics.median(xs), 'max': max(xs),
            'mean': statistics.fmean(xs), 'values': xs}


def aggregate(records, study=None):
    """records: member_record dicts. study: {fsk: {broken, sequence, ti_us, tp_us}} (optional).
    Returns {'cells': [...]} sorted by (fss, fsk)."""
    cells = collections.OrderedDict()
    for r in sorted(records, key=lambda r: (r['fss'], r['fsk'], r['member'])):
        key = (r['fss'], r['fsk'])
        c = cells.setdefault(key, [])
        if any(o['member'] == r['member'] for o in c):
            raise EnsembleError(f'cell FSs {key[0]} FSk {key[1]}: member {r["member"]} twice')
        c.append(r)
    out = []
    for (fss, fsk), ms in cells.items():
        n = len(ms)
        hist = collections.Counter(bin_of(m['broken']) for m in ms)
        broke = [m for m in ms if m['broken'] > 0]
        seqs = collections.Counter(m['sequence'] for m in ms)
        cell = {
            'fss': fss, 'fsk': fsk, 'members': n,
            'member_ids': [m['member'] for m in ms],
            'count_fraction': {b: hist.get(b, 0) / n for b in BINS},
            'count_members': {b: hist.get(b, 0) for b in BINS},
            'mean_broken': statistics.fmean(m['broken'] for m in ms),
            'sequences': dict(seqs.most_common()),
            'ti_us': stats([m['ti_us'] for m in broke]),
            'tp_us': stats([m['tp_us'] for m in broke]),
            'perforated_fraction': sum(m['perforated'] for m in ms) / n,
            # the first yarn element eroded, also in members where no yarn is cut
            't_first_erosion_us': stats([m['t_first_erosion_us'] for m in ms
                                         if m.get('t_first_erosion_us') is not None]),
            'v_end': stats([m['v_end'] for m in ms if m['v_end'] is not None]),
            'energy_error': stats([m['energy_error'] for m in ms
                                   if m.get('energy_error') is not None]),
            'absorbed_J': stats([m['absorbed_J'] for m in ms if m.get('absorbed_J') is not None]),
        }
        if study and fsk in study:
            s = study[fsk]
            cell['study'] = s
            cell['fraction_as_study'] = (hist.get(bin_of(s['broken']), 0) / n)
        out.append(cell)
    return {'bins': BINS, 'cells': out}


def read_outs(roots):
    """read_out over several OUT folders, together. A pending member is named with its OUT when
    there is more than one, so that it can be found."""
    records, pending, study = [], [], {}
    for root in roots:
        r, p, s = read_out(root)
        records += r
        pending += p if len(roots) == 1 else [os.path.join(root, x) for x in p]
        study.update(s)
    return records, pending, study


def read_out(root):
    """Member records and pending member folders under an ensemble.sh OUT folder."""
    records, pending, study = [], [], {}
    cell_re = re.compile(r'^fss(.+)_fsk(.+)$')
    for cname in sorted(os.listdir(root)):
        cdir = os.path.join(root, cname)
        if not (os.path.isdir(cdir) and cell_re.match(cname)):
            continue
        for mname in sorted(os.listdir(cdir)):
            mdir = os.path.join(cdir, mname)
            if not (os.path.isdir(mdir) and re.match(r'^m\d+$', mname)):
                continue
            meta_f = os.path.join(mdir, 'member.json')
            sum_f = os.path.join(mdir, 'run', 'summary.json')
            if not os.path.isfile(meta_f):
                pending.append(os.path.join(cname, mname))
                continue
            if not os.path.isfile(sum_f):
                raise EnsembleError(f'{mdir}: member.json but no run/summary.json')
            with open(meta_f) as fh:
                meta = json.load(fh)
            with open(sum_f) as fh:
                summary = json.load(fh)
            if int(meta.get('member', -1)) != int(mname[1:]):
                raise EnsembleError(f'{meta_f}: member {meta.get("member")} in folder {mname}')
            records.append(member_record(meta, summary, mdir))
            s = summary.get('study')
            if isinstance(s, dict) and 'broken' in s and 'fsk' in s:
                us = lambda t: None if t is None else t * 1e6
                study[float(s['fsk'])] = {'broken': s['broken'], 'sequence': s.get('sequence'),
                                          'ti_us': us(s.get('ti')), 'tp_us': us(s.get('tp'))}
    return records, pending, study


SAME_KEYS = ('broken', 'sequence', 'ti_us', 'tp_us', 'v_end')


def merge_members(records, earlier, where):
    """records (from OUT folders) plus the member records of an earlier aggregate. A member in
    both must be the same run (the same figures to round-off of the JSON), not a silent pick."""
    have = {(r['fss'], r['fsk'], r['member']): r for r in records}
    out = list(records)
    for e in earlier:
        for k in ('fss', 'fsk', 'member', 'vz', 'broken', 'sequence', 'ti_us', 'tp_us',
                  'perforated', 'v_end'):
            if k not in e:
                raise EnsembleError(f'{where}: a member has no "{k}"')
        bin_of(e['broken'])
        key = (float(e['fss']), float(e['fsk']), int(e['member']))
        if key in have:
            r = have[key]
            for k in SAME_KEYS:
                a, b = r[k], e[k]
                same = (a == b if not isinstance(a, float) or not isinstance(b, float)
                        else abs(a - b) <= 1e-9 * max(1.0, abs(a)))
                if not same:
                    raise EnsembleError(f'{where}: FSs {key[0]:g} FSk {key[1]:g} member {key[2]}: '
                                        f'{k} {b!r} there, {a!r} in the OUT folder')
            continue
        r = dict(e, fss=key[0], fsk=key[1], member=key[2], source=where)
        have[key] = r
        out.append(r)
    return out


def fmt_stats(s):
    if s is None:
        return '-'
    return f"{s['min']:.2f} / {s['median']:.2f} / {s['max']:.2f}"


def count_map(agg, records):
    """The friction map: one row per FSs, one column per FSk, each cell the members' broken-yarn
    counts in member order ('-' where the cell has no member)."""
    fss = sorted({c['fss'] for c in agg['cells']})
    fsk = sorted({c['fsk'] for c in agg['cells']})
    by = {(c['fss'], c['fsk']): c for c in agg['cells']}
    counts = {}
    for m in records:
        counts.setdefault((m['fss'], m['fsk']), []).append((m['member'], m['broken']))
    lines = ['| FSs \\ FSk | ' + ' | '.join(f'{k:g}' for k in fsk) + ' |',
             '|---|' + '---|' * len(fsk)]
    for s in fss:
        row = []
        for k in fsk:
            if (s, k) not in by:
                row.append('-')
            else:
                row.append(', '.join(str(b) for _, b in sorted(counts.get((s, k), []))))
        lines.append(f'| {s:g} | ' + ' | '.join(row) + ' |')
    return lines


def markdown(agg, records, pending):
    lines = []
    if len({c['fss'] for c in agg['cells']}) > 1 or len({c['fsk'] for c in agg['cells']}) > 1:
        lines += ['Broken yarns per member (member 0, 1, ...):', ''] + count_map(agg, records) + ['']
    lines += ['| FSs | FSk | N | 0 | 1 | 2 | 3 | 4 | 5+ | study | ti us min / median / max | '
             'tp us min / median / max | first erosion us (members) | perforated | sequences (members) | '
             'v at end m/s min / median / max | energy error max |',
             '|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|']
    for c in agg['cells']:
        fr = ' | '.join(f"{c['count_fraction'][b]:.2f}" if c['count_members'][b] else '0'
                        for b in BINS)
        st = c.get('study')
        sts = (f"{st['broken']} ({st['ti_us']:.1f} / {st['tp_us']:.1f} us)" if st else '-')
        seqs = '; '.join(f'{s} ({k})' for s, k in c['sequences'].items())
        fe = c['t_first_erosion_us']
        fe = '-' if fe is None else f"{fmt_stats(fe)} ({fe['n']})"
        lines.append(f"| {c['fss']:g} | {c['fsk']:g} | {c['members']} | {fr} | {sts} | "
                     f"{fmt_stats(c['ti_us'])} | {fmt_stats(c['tp_us'])} | "
                     f"{fe} | "
                     f"{c['perforated_fraction']:.2f} | {seqs} | {fmt_stats(c['v_end'])} | "
                     f"{'-' if c['energy_error'] is None else format(c['energy_error']['max'], '.1e')} |")
    lines += ['', '| FSs | FSk | member | vz m/s | broken | sequence | ti us | tp us | zi mm | zp mm | '
              'first erosion us | eroded yarn elements | perforated (t_through us) | v at end m/s | '
              'absorbed J | energy error |',
              '|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|']
    f2 = lambda x: '-' if x is None else f'{x:.2f}'
    fx = lambda x: '-' if x is None else f'{x:.1e}'
    for r in sorted(records, key=lambda r: (r['fss'], r['fsk'], r['member'])):
        perf = f"yes ({r['t_through_us']:.0f})" if r['perforated'] and r['t_through_us'] else (
            'yes' if r['perforated'] else 'no')
        lines.append(f"| {r['fss']:g} | {r['fsk']:g} | {r['member']} | {r['vz']:.7g} | {r['broken']} | "
                     f"{r['sequence']} | {f2(r['ti_us'])} | {f2(r['tp_us'])} | {f2(r.get('zi_mm'))} | {f2(r.get('zp_mm'))} | "
                     f"{f2(r.get('t_first_erosion_us'))} | "
                     f"{r.get('eroded_yarn_elements', '-')} | {perf} | {f2(r['v_end'])} | "
                     f"{f2(r.get('absorbed_J'))} | {fx(r.get('energy_error'))} |")
    if pending:
        lines += ['', 'pending (not finished): ' + ', '.join(pending)]
    return '\n'.join(lines) + '\n'


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('root', nargs='+')
    ap.add_argument('--members-from', action='append', default=[], metavar='FILE')
    ap.add_argument('--out')
    ap.add_argument('--json')
    ap.add_argument('--md')
    a = ap.parse_args(argv)
    try:
        records, pending, study = read_outs(a.root)
        for f in a.members_from:
            with open(f) as fh:
                earlier = json.load(fh)
            if not isinstance(earlier, dict) or not isinstance(earlier.get('members'), list):
                raise EnsembleError(f'{f}: no "members" list (not an ensemble.py aggregate)')
            records = merge_members(records, earlier['members'], f)
        if not records:
            raise EnsembleError(f'{", ".join(a.root)}: no finished member (no fss*_fsk*/m*/member.json)')
        agg = aggregate(records, study)
        agg['members'] = sorted(records, key=lambda r: (r['fss'], r['fsk'], r['member']))
    except (EnsembleError, OSError, ValueError, KeyError) as e:
        print(f'ensemble.py: {e}', file=sys.stderr)
        return 2
    agg['pending'] = pending
    agg['perturbation'] = ('member i: bullet initial velocity vz * (1 + i * rel), member 0 '
                           'unperturbed (ensemble.sh)')
    for f in (a.out, a.json):
        if f:
            with open(f + '.tmp', 'w') as fh:
                json.dump(agg, fh, indent=1)
                fh.write('\n')
            os.replace(f + '.tmp', f)
    md = markdown(agg, records, pending)
    if a.md:
        with open(a.md, 'w') as fh:
            fh.write(md)
    print(md, end='')
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
