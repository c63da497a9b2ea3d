#!/usr/bin/env python3
"""What the steps of each Table 1 column are (issue 10): per dominant action, the number of
steps Table 1 scores, the mean commanded and executed speeds, how many have a slow
translational command, the nominal model's cosine (command vs executed velocity) and the best
cosine any constant direction per column can reach (|mean of the unit executed velocities|).

Usage: table1_columns.py DEMO.csv...   (dvpf_sim CSVs with commanded velocities)

Emulates io::resample (states linearly interpolated, the command held, dt 0.0625 s) and
ActionBasis::beta / dominant on the default lattice (34 x 34 x 21 x 16 over 5 x 5 x 2 m); the
step counts equal `dvpf_learn transition`'s "counts" for the same files. Standard library only.
"""
import bisect
import math
import sys

DT = 0.0625
CELL = [5.0 / 33, 5.0 / 33, 2.0 / 20, 2 * math.pi / 16]
SCALE = [c / DT for c in CELL]
NAMES = ["+x", "-x", "+y", "-y", "+z", "-z", "+yaw", "-yaw"]
MIN_SPEED = 0.05  # Table 1 skips steps whose executed speed is below this
SLOW = 0.2        # StepRule::moving_speed_mps


def norm(v):
    return math.sqrt(sum(x * x for x in v))


def steps(path):
    rows = [list(map(float, line.split(","))) for line in open(path).read().split("\n")[1:] if line]
    t = [r[0] for r in rows]
    state = [r[1:5] for r in rows]
    cmd = [r[5:9] for r in rows]
    for i in range(1, len(state)):  # unwrap yaw
        state[i][3] -= 2 * math.pi * round((state[i][3] - state[i - 1][3]) / (2 * math.pi))
    n = int(math.floor((t[-1] - t[0]) / DT + 1e-9))
    s, c, i = [], [], 0
    for k in range(n + 1):
        tk = min(t[0] + k * DT, t[-1])
        while i + 2 < len(t) and t[i + 1] <= tk:
            i += 1
        w = min(1.0, max(0.0, (tk - t[i]) / (t[i + 1] - t[i])))
        s.append([(1 - w) * a + w * b for a, b in zip(state[i], state[i + 1])])
        c.append(cmd[bisect.bisect_right(t, tk) - 1])
    for k in range(n):
        yield c[k], [(s[k + 1][a] - s[k][a]) / DT for a in range(4)]


def main(files):
    cols = {n: [] for n in NAMES}
    for f in files:
        for c, v in steps(f):
            l1 = sum(abs(c[a] / SCALE[a]) for a in range(4))
            if l1 < 1e-9 or norm(v[:3]) < MIN_SPEED:
                continue
            beta = []
            for a in range(4):
                x = c[a] / SCALE[a] / l1
                beta += [max(x, 0.0), max(-x, 0.0)]
            j = max(range(8), key=lambda q: beta[q])
            cs, vs = norm(c[:3]), norm(v[:3])
            cos = sum(p * q for p, q in zip(v[:3], c[:3])) / (vs * cs) if cs > 1e-9 else None
            cols[NAMES[j]].append((cs, abs(c[3]), vs, abs(c[2]), abs(v[2]), cos,
                                   [x / vs for x in v[:3]]))
    mean = lambda xs: sum(xs) / len(xs) if xs else float("nan")
    print("%-5s %5s %7s %8s %7s %7s %7s %7s %8s %8s" % (
        "col", "steps", "|cmd|", "|yawcmd|", "|exec|", "|cmd_z|", "|v_z|", "cmd<0.2",
        "cos(c,v)", "bound"))
    total_bound, total = 0.0, 0
    for n in NAMES:
        r = cols[n]
        if not r:
            print("%-5s %5d" % (n, 0))
            continue
        u = norm([sum(x[6][a] for x in r) for a in range(3)])
        total_bound += u
        total += len(r)
        print("%-5s %5d %7.3f %8.3f %7.3f %7.3f %7.3f %7d %8.3f %8.3f" % (
            n, len(r), mean([x[0] for x in r]), mean([x[1] for x in r]),
            mean([x[2] for x in r]), mean([x[3] for x in r]), mean([x[4] for x in r]),
            sum(x[0] < SLOW for x in r), mean([x[5] for x in r if x[5] is not None]),
            u / len(r)))
    if total:
        print("all: best constant direction per column %.3f over %d steps" % (
            total_bound / total, total))


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
