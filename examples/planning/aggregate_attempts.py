"""Sums the attempts.csv files of several centauro_shelf runs (for example the full protocol run
one problem and one method at a time with --only and --methods, so that it can be resumed) into one
table: per method and task, success rate, mean and median runtime (with and without the field
build), joint path and combined tool path over the successful attempts; then per-problem success.

usage: python3 aggregate_attempts.py DIR [DIR ...]   (every attempts.csv below the DIRs is read)
"""
import csv
import glob
import os
import statistics
import sys

rows = []
for root in sys.argv[1:]:
    for f in glob.glob(os.path.join(root, "**", "attempts.csv"), recursive=True):
        with open(f, newline="") as fh:
            rows += list(csv.DictReader(fh))
if not rows:
    sys.exit("aggregate_attempts.py: no attempts.csv below " + " ".join(sys.argv[1:]))
methods = sorted({r['method'] for r in rows}, key=lambda m: ['Ours', 'Ours-OV', 'RRTConnect', 'KPIECE'].index(m))
print('| method | task | problems | attempts | success | mean s (w/o field) | median s (w/o field) | joint rad | tool path cm |')
print('|---|---|---|---|---|---|---|---|---|')
for m in methods:
    for t in ['Easy', 'Hard']:
        rs = [r for r in rows if r['method'] == m and r['task'] == t]
        if not rs: continue
        ok = [r for r in rs if r['success'] == '1']
        probs = len({r['problem'] for r in rs})
        rt = [float(r['runtime_s']) for r in ok]; rw = [float(r['runtime_without_field_s']) for r in ok]
        jp = [float(r['joint_path_rad']) for r in ok]; ee = [float(r['eef_left_cm']) + float(r['eef_right_cm']) for r in ok]
        print(f"| {m} | {t} | {probs} | {len(rs)} | {len(ok)/len(rs):.3f} | {statistics.mean(rt):.2f} ({statistics.mean(rw):.2f}) | {statistics.median(rt):.2f} ({statistics.median(rw):.2f}) | {statistics.mean(jp):.1f} | {statistics.mean(ee):.0f} |")
print()
print('per problem success:')
for m in methods:
    for t in ['Easy', 'Hard']:
        per = {}
        for r in rows:
            if r['method'] == m and r['task'] == t:
                per.setdefault(r['problem'], []).append(r['success'] == '1')
        print(m, t, ', '.join(f"{p} {sum(v)}/{len(v)}" for p, v in sorted(per.items())))
