"""Width drift of the weak-periodic shear box with and without WeakPeriodicEngine's position term.

Run:  scripts/yade-ext -n -x studies/width_drift.py [OUT_DIR [STRAIN [CONSOLIDATION_STRAIN]]]
      (default out/width-drift, strain 0.6; CONSOLIDATION_STRAIN, default 2, bounds each run's consolidation:
      run_shear_box.py's consolidationStrain, which the quick size lowers to 0.2 so that the setting that never
      settles gives up ten times sooner)
Runs studies/run_shear_box.py (400 disks, inertial number 1e-3, p0 = 100 kPa, the top's height fixed:
constant volume, horizontal coupling only as in the paper) for positionStiffness 0 (the paper's
velocity-only coupling), 0.001 and 0.01, each in its own YADE process, and prints the
relative width change and the normal stress at strain 0.15, 0.3, 0.45 and the end. Each run is first
consolidated at p0 with no shear (as every shear box run): a setting whose coupling cannot hold the layer at
rest stops there, recorded as 'not consolidated' with the normal stress it held [Pa]; a run stopped during
the shear (blown up, or its disks lost: the run's health check) keeps the frames recorded up to there, its
outcome 'stopped at strain X: why'. Writes OUT_DIR/width-drift.csv (tidy: one row per setting and strain) and each run in
OUT_DIR/ps<value>/ (with its output in log.txt). Exits 1 if a run failed otherwise.
"""
import csv
import os
import re
import subprocess
import sys
import time

from dem import sweep  # studies/ is on the path; under YADE __file__ names YADE's launcher, not this script
out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join('out', 'width-drift')
strain = float(sys.argv[2]) if len(sys.argv) > 2 else 0.6
consolidation_strain = float(sys.argv[3]) if len(sys.argv) > 3 else 2.0
rows = []
for ps in (0.0, 0.001, 0.01):
    out = os.path.join(out_dir, 'ps%g' % ps)
    t = time.time()
    r = subprocess.run([sweep.launcher(), '-n', '-x', os.path.join(sweep.ROOT, 'studies', 'run_shear_box.py'),
                        out, 'positionStiffness=%r' % ps, 'inertial=1e-3', 'strain=%r' % strain, 'normalControl=fixed', 'coupling=velocity',
                        'vertical=0', 'consolidationStrain=%r' % consolidation_strain], capture_output=True, text=True, stdin=subprocess.DEVNULL)
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, 'log.txt'), 'w') as f:  # the run's own output, for a failure's reason
        f.write(r.stdout + r.stderr)
    text = r.stdout + r.stderr
    stopped = re.findall(r'FAILED at strain ([0-9.e+-]+): (?:[\w.]+: )?(.*?); what was recorded is in', text)
    settle = re.findall(r'consolidation did not settle at [^:]*: normal stress ([0-9.e+-]+) Pa', text)
    if r.returncode != 0 and not (stopped and os.path.exists(os.path.join(out, 'series.csv'))):
        # a coupling that cannot hold the layer at rest is a result too; any other failure is not
        outcome = 'not consolidated' if settle else 'failed (rc %d)' % r.returncode
        rows.append(dict(positionStiffness=ps, strain=0.0 if settle else float('nan'), widthChangePercent=float('nan'),
                         normalStress=float(settle[-1]) if settle else float('nan'), stressRatio=float('nan'),
                         mismatchOverV=float('nan'), wallSeconds=time.time() - t, outcome=outcome))
        print('width-drift: positionStiffness %g %s' % (ps, outcome + (' (normal stress %s Pa at the end)' % settle[-1]
                                                                       if settle else '')), flush=True)
        continue
    # sheared to the end, or stopped on the way (blew up, lost its disks): the frames recorded up to there
    outcome = 'completed' if r.returncode == 0 else 'stopped at strain %s: %s' % stopped[-1]
    series = list(csv.DictReader(line for line in open(os.path.join(out, 'series.csv')) if not line.startswith('#')))
    w0 = float(series[0]['width'])
    end = float(series[-1]['strain'])
    picked = []
    for target in [g for g in (0.15, 0.3, 0.45) if g < end] + [strain if r.returncode == 0 else end]:
        row = min(series, key=lambda x: abs(float(x['strain']) - target))
        if row in picked:  # a stop between two targets: its last frame once
            continue
        picked.append(row)
        rows.append(dict(positionStiffness=ps, strain=float(row['strain']), widthChangePercent=100 * (float(row['width']) / w0 - 1),
                         normalStress=float(row['normalStress']), stressRatio=float(row['stressRatio']),
                         mismatchOverV=float(row['mismatchOverV']), wallSeconds=time.time() - t, outcome=outcome))
    print('width-drift: positionStiffness %g %s in %.0f s' % (ps, outcome, time.time() - t), flush=True)
os.makedirs(out_dir, exist_ok=True)
with open(os.path.join(out_dir, 'width-drift.csv'), 'w', newline='') as f:
    f.write('# width drift, shear box N=400, I=1e-3, p0=1e5 Pa, height fixed, horizontal coupling, %s\n' % time.strftime('%Y-%m-%d'))
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
print('%18s %8s %14s %16s %12s %12s  %s' % ('positionStiffness', 'strain', 'width change %', 'normalStress Pa', 'stressRatio',
                                            'mismatch/V', 'outcome'))
for r in rows:
    print('%18g %8.3f %14.2f %16.4g %12.3f %12.3f  %s' % (r['positionStiffness'], r['strain'], r['widthChangePercent'],
                                                       r['normalStress'], r['stressRatio'], r['mismatchOverV'], r['outcome']))
failed = [r for r in rows if r['outcome'].startswith('failed')]
if failed:  # a run that did not blow up but failed is not a result: say so and exit non-zero
    print('width-drift: %d setting(s) failed; see %s/ps*/log.txt' % (len(failed), out_dir), flush=True)
    sys.exit(1)
