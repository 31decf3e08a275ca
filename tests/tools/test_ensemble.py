"""Bookkeeping of the single-layer ensemble (examples/single_layer/ensemble.py) on synthetic
member folders: the per-cell fractions, ti / tp statistics, pending members and the errors.
    python3 test_ensemble.py SOURCE_DIR
"""
import io
import json
import os
import sys
import tempfile
import unittest
from contextlib import redirect_stdout, redirect_stderr

sys.path.insert(0, os.path.join(sys.argv.pop(1) if len(sys.argv) > 1 else '.', 'examples',
                                'single_layer'))
import ensemble  # noqa: E402


def write_member(root, fss, fsk, i, count, ti=None, tp=None, perforated=False, v=250.0,
                 finished=True, summary_fsk=None, study=None, first=None, energy=None):
    d = os.path.join(root, f'fss{fss}_fsk{fsk}', f'm{i}')
    os.makedirs(os.path.join(d, 'run'))
    seq = ' -> '.join(f'W{k}' for k in range(count)) if count else ''
    s = {'broken_yarns': {'count': count, 'sequence': seq}, 'fsk': fsk if summary_fsk is None else summary_fsk,
         'ti': ti, 'tp': tp, 'perforated': perforated, 'residual_velocity': v,
         't_through': 5e-5 if perforated else None,
         't_first_yarn_erosion': ti if first is None else first}
    if study:
        s['study'] = study
    if energy:
        s['energy'] = energy
    with open(os.path.join(d, 'run', 'summary.json'), 'w') as fh:
        json.dump(s, fh)
    if finished:
        with open(os.path.join(d, 'member.json'), 'w') as fh:
            json.dump({'fss': fss, 'fsk': fsk, 'member': i, 'rel': 1e-6, 'vz0': -300,
                       'vz': -300 * (1 + i * 1e-6)}, fh)


class Ensemble(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.root = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def test_fractions_and_times(self):
        st = {'broken': 4, 'fsk': 0.1, 'sequence': 'x', 'ti': 25.8e-6, 'tp': 33.6e-6}
        # Cell 0.2 / 0.1: counts 0, 4, 4, 2, 7, 0 -> 0: 2/6, 2: 1/6, 4: 2/6, 5+: 1/6.
        for i, (c, ti, tp) in enumerate([(0, None, None), (4, 10e-6, 33e-6), (4, 12e-6, 35e-6),
                                         (2, 20e-6, 21e-6), (7, 8e-6, 40e-6), (0, None, None)]):
            write_member(self.root, 0.2, 0.1, i, c, ti, tp, perforated=c > 0, study=st)
        # Cell 0.2 / 0: one member, 1 yarn; one with an eroded element but no yarn cut; a third
        # pending (no member.json).
        write_member(self.root, 0.2, 0, 0, 1, 15e-6, 15e-6)
        write_member(self.root, 0.2, 0, 2, 0, first=30e-6)
        write_member(self.root, 0.2, 0, 1, 3, 1e-6, 2e-6, finished=False)
        recs, pending, study = ensemble.read_out(self.root)
        agg = ensemble.aggregate(recs, study)
        self.assertEqual(pending, [os.path.join('fss0.2_fsk0', 'm1')])
        self.assertEqual(agg['cells'][0]['member_ids'], [0, 2])
        self.assertEqual([(c['fss'], c['fsk']) for c in agg['cells']], [(0.2, 0.0), (0.2, 0.1)])
        c0, c1 = agg['cells']
        self.assertEqual(c0['members'], 2)
        self.assertEqual(c0['count_fraction'], {'0': 0.5, '1': 0.5, '2': 0, '3': 0, '4': 0, '5+': 0})
        self.assertEqual(c0['ti_us']['n'], 1)  # ti only over members that cut a yarn
        self.assertEqual(c0['t_first_erosion_us']['n'], 2)
        self.assertAlmostEqual(c0['t_first_erosion_us']['max'], 30.0, places=9)
        self.assertEqual(c1['members'], 6)
        want = {'0': 2 / 6, '1': 0, '2': 1 / 6, '3': 0, '4': 2 / 6, '5+': 1 / 6}
        for b, f in want.items():
            self.assertAlmostEqual(c1['count_fraction'][b], f, places=12, msg=b)
        self.assertAlmostEqual(sum(c1['count_fraction'].values()), 1.0, places=12)
        self.assertAlmostEqual(c1['mean_broken'], 17 / 6, places=12)
        self.assertEqual(c1['ti_us']['n'], 4)
        self.assertAlmostEqual(c1['ti_us']['min'], 8.0, places=9)
        self.assertAlmostEqual(c1['ti_us']['median'], 11.0, places=9)
        self.assertAlmostEqual(c1['tp_us']['max'], 40.0, places=9)
        self.assertAlmostEqual(c1['perforated_fraction'], 4 / 6, places=12)
        self.assertEqual(c1['sequences']['(none)'], 2)
        self.assertEqual(c1['study']['broken'], 4)
        self.assertAlmostEqual(c1['fraction_as_study'], 2 / 6, places=12)
        self.assertNotIn('study', c0)  # its summary carries no study entry

    def test_main_writes_json_and_table(self):
        write_member(self.root, 0.2, 0.1, 0, 4, 10e-6, 33e-6, perforated=True)
        write_member(self.root, 0.2, 0.1, 1, 0)
        out = os.path.join(self.root, 'agg.json')
        buf = io.StringIO()
        with redirect_stdout(buf):
            rc = ensemble.main([self.root, '--out', out])
        self.assertEqual(rc, 0)
        with open(out) as fh:
            agg = json.load(fh)
        self.assertEqual(agg['cells'][0]['count_members'], {'0': 1, '1': 0, '2': 0, '3': 0, '4': 1, '5+': 0})
        self.assertEqual(len(agg['members']), 2)
        self.assertIn('| 0.2 | 0.1 | 2 | 0.50 | 0 | 0 | 0 | 0.50 | 0 |', buf.getvalue())

    def test_errors(self):
        write_member(self.root, 0.2, 0.1, 0, 4, 10e-6, 33e-6, summary_fsk=0.2)
        with redirect_stderr(io.StringIO()) as err, redirect_stdout(io.StringIO()):
            self.assertEqual(ensemble.main([self.root]), 2)
        self.assertIn('FSk 0.2', err.getvalue())
        with self.assertRaises(ensemble.EnsembleError):
            ensemble.bin_of(-1)
        r = {'fss': 0.2, 'fsk': 0.1, 'member': 0, 'broken': 0, 'sequence': '(none)', 'ti_us': None,
             'tp_us': None, 'perforated': False, 'v_end': 1.0}
        with self.assertRaises(ensemble.EnsembleError):
            ensemble.aggregate([r, dict(r)])
        with self.assertRaises(ensemble.EnsembleError):  # broken yarns without ti
            ensemble.member_record({'fss': 0.2, 'fsk': 0.1, 'member': 0, 'vz': -300},
                                   {'broken_yarns': {'count': 2}, 'ti': None, 'tp': None}, 'x')

    def test_energy_map_and_several_outs(self):
        a, b = os.path.join(self.root, 'a'), os.path.join(self.root, 'b')
        # glstat ratio 0.9999 .. 1.0002: the error is the larger departure, 2e-4.
        write_member(a, 0, 0.1, 0, 3, 16e-6, 25e-6, perforated=True,
                     energy={'energy_ratio_min': 0.9999, 'energy_ratio_max': 1.0002, 'absorbed': 6.5})
        write_member(a, 0, 0.1, 1, 2, 20e-6, 27e-6, perforated=True,
                     energy={'energy_ratio_min': 0.99995, 'energy_ratio_max': 1.0, 'absorbed': 8.0})
        write_member(b, 0.2, 0, 0, 0)  # no energy block: none counted, no error
        write_member(b, 0.2, 0, 1, 1, 1e-6, 2e-6, finished=False)
        recs, pending, _ = ensemble.read_outs([a, b])
        self.assertEqual(pending, [os.path.join(b, 'fss0.2_fsk0', 'm1')])
        agg = ensemble.aggregate(recs)
        c = {(x['fss'], x['fsk']): x for x in agg['cells']}
        self.assertAlmostEqual(c[(0.0, 0.1)]['energy_error']['max'], 2e-4, places=12)
        self.assertAlmostEqual(c[(0.0, 0.1)]['energy_error']['min'], 5e-5, places=12)
        self.assertAlmostEqual(c[(0.0, 0.1)]['absorbed_J']['median'], 7.25, places=12)
        self.assertIsNone(c[(0.2, 0.0)]['energy_error'])
        # The map: rows FSs, columns FSk, members' counts in member order, '-' for no cell.
        m = ensemble.count_map(agg, recs)
        self.assertEqual(m[0], '| FSs \\ FSk | 0 | 0.1 |')
        self.assertEqual(m[2], '| 0 | - | 3, 2 |')
        self.assertEqual(m[3], '| 0.2 | 0 | - |')
        buf = io.StringIO()
        with redirect_stdout(buf):
            self.assertEqual(ensemble.main([a, b]), 0)
        self.assertIn('| 0 | - | 3, 2 |', buf.getvalue())
        self.assertIn('| 6.50 | 2.0e-04 |', buf.getvalue())
        # The same member in two OUT folders is an error, not a silent pick.
        write_member(b, 0, 0.1, 0, 3, 16e-6, 25e-6)
        with redirect_stderr(io.StringIO()) as err, redirect_stdout(io.StringIO()):
            self.assertEqual(ensemble.main([a, b]), 2)
        self.assertIn('member 0 twice', err.getvalue())

    def test_members_from_an_earlier_aggregate(self):
        write_member(self.root, 0.2, 0.1, 0, 3, 16e-6, 25e-6, perforated=True, v=291.5)
        earlier = os.path.join(self.tmp.name, 'earlier.json')
        with redirect_stdout(io.StringIO()):
            self.assertEqual(ensemble.main([self.root, '--out', earlier]), 0)
        with open(earlier) as fh:
            agg = json.load(fh)
        # Member 1 of the earlier run, whose folder is gone; member 0 is in both and agrees.
        m1 = dict(agg['members'][0], member=1, vz=-300.0003, broken=2, sequence='W0 -> W1')
        agg['members'].append(m1)
        with open(earlier, 'w') as fh:
            json.dump(agg, fh)
        out = os.path.join(self.tmp.name, 'merged.json')
        with redirect_stdout(io.StringIO()):
            self.assertEqual(ensemble.main([self.root, '--members-from', earlier, '--out', out]), 0)
        with open(out) as fh:
            merged = json.load(fh)
        self.assertEqual([m['member'] for m in merged['members']], [0, 1])
        self.assertEqual(merged['cells'][0]['count_members']['2'], 1)
        self.assertEqual(merged['cells'][0]['count_members']['3'], 1)
        self.assertEqual(merged['members'][1]['source'], earlier)
        # A member in both that does not agree is an error naming the figure.
        agg['members'][0]['tp_us'] = 26.0
        with open(earlier, 'w') as fh:
            json.dump(agg, fh)
        with redirect_stderr(io.StringIO()) as err, redirect_stdout(io.StringIO()):
            self.assertEqual(ensemble.main([self.root, '--members-from', earlier]), 2)
        self.assertIn('tp_us', err.getvalue())
        with open(earlier, 'w') as fh:
            json.dump({'cells': []}, fh)
        with redirect_stderr(io.StringIO()) as err, redirect_stdout(io.StringIO()):
            self.assertEqual(ensemble.main([self.root, '--members-from', earlier]), 2)
        self.assertIn('no "members"', err.getvalue())

    def test_empty_is_an_error(self):
        with redirect_stderr(io.StringIO()) as err:
            self.assertEqual(ensemble.main([self.root]), 2)
        self.assertIn('no finished member', err.getvalue())


if __name__ == '__main__':
    unittest.main()
