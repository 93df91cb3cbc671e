"""Table 2 and Table 3b errors of each experiments run (issue 36's shape-criterion study)."""
import json, sys
t3b = json.load(open(sys.argv[1]))
meas3 = {r['fabric']: {float(k): v for k, v in r['success_rate_pct'].items()} for r in t3b['rows']}
def bracket(cells):
    # the measured bracket: the first pair of lengths where the rate crosses 50 %
    pts = sorted(cells.items())
    for (a, ra), (b, rb) in zip(pts, pts[1:]):
        if ra < 50 <= rb:
            return (a, b)
    return None
def summary(path):
    d = json.load(open(path))
    e2, e3, e15_3, inb3 = [], [], [], 0
    cells_out = []
    for t in d['tables']:
        if t['experiment'] == 'Table 2':
            for c in t['cells']:
                e2.append(abs(c['predicted_pct'] - c['measured_pct']))
        else:
            m = meas3[t['fabric']]
            for c in t['cells']:
                L = c['strip_length_cm']
                if L in m and c.get('predicted_pct') is not None:
                    e3.append(abs(c['predicted_pct'] - m[L]))
                    e15_3.append(abs((100 if c['eq15'] else 0) - m[L]))
            b = bracket(m)
            if b and t['threshold_cm'] is not None and b[0] <= t['threshold_cm'] <= b[1]:
                inb3 += 1
        cells_out.append((t['fabric'], t['l_cm'], [c.get('predicted_pct') for c in t['cells']], t['threshold_cm']))
    return d, sum(e2)/len(e2), sum(e3)/len(e3), sum(e15_3)/len(e15_3), inb3, cells_out
for p in sys.argv[2:]:
    d, m2, m3, m15, inb3, cells = summary(p)
    print(f"{p}: Table 2 {m2:.1f} pts, {d['table2_thresholds_in_bracket']} of 3 in bracket; Table 3b {m3:.1f} pts (Eq. 15 {m15:.1f}), {inb3} of 3 in bracket; all 30 cells {(m2*9+m3*21)/30:.1f}")
    for f, l, pr, th in cells:
        print("   ", f, l, pr, th)
