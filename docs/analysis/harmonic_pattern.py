#!/usr/bin/env python3
"""One-per-wavelength pattern of a cnoidal-tank run, read from its VTK frames.

Usage: python3 harmonic_pattern.py RUN_DIR X0_M X1_M [STEP]

RUN_DIR is a `surfbreak sph --case cnoidal-tank --out RUN_DIR --json > RUN_DIR.json` run
(frames in RUN_DIR/frames, the JSON beside it: dp_m, celerity_theory_m_s; L = 2 m, h = 0.3 m,
the study's tank). Python 3 standard library only; session 29 used it on session 28's runs
(docs/verification.md, issue 6 known gaps).

eta(x, t) is the fluid particles' count in columns 5 dp wide (count dp^2 / width - h). For
windows of one wave period T = L / c, starting every STEP frames (default 5), it prints

- the period-mean level over X0..X1 and its Fourier coefficient at k = 2 pi / L (mm, deg):
  a hump of the mean level fixed in x or drifting slowly;
- at every column, the period-demodulated harmonics a_n(x) = (2/T) int eta exp(i n w t) dt
  (w = 2 pi / T, n = 1, 2, 3), their mean |a_n| (mm), and the one-per-wavelength part of
  |a_n(x)| / mean (eps_n, %, and its phase, deg): a pattern of the wave's local amplitude.
  A pattern drifting at v turns the phase at -k v; a crest crossing it sees a period
  L / (c - v).

The trapezoid over each window takes its last interval partially, so that the train (period
T) averages out of the mean to well under 0.1 mm at 0.05 s frames. The column counts' noise
sets a floor of about 0.1-0.2 mm on every printed amplitude (the t = 0 rows show it). Column
levels are cached in RUN_DIR_eta.json.
"""
import cmath
import glob
import json
import math
import os
import sys


def column_levels(run, x0, x1, dp, depth):
    cache = run + "_eta.json"
    if os.path.exists(cache):
        return json.load(open(cache))
    width = 5 * dp
    nb = int(round((x1 - x0) / width))
    ts, etas = [], []
    for f in sorted(glob.glob(run + "/frames/frame_*.vtk")):
        with open(f) as fh:
            fh.readline()
            t = float(fh.readline().split("t_s=")[1].split()[0])
            fh.readline()
            fh.readline()
            n = int(fh.readline().split()[1])
            xs = [float(fh.readline().split()[0]) for _ in range(n)]
            while not fh.readline().startswith("LOOKUP_TABLE"):
                pass
            kinds = [int(fh.readline()) for _ in range(n)]
        cnt = [0] * nb
        for x, k in zip(xs, kinds):
            if k == 0 and x0 <= x < x1:
                cnt[min(int((x - x0) / width), nb - 1)] += 1
        ts.append(t)
        etas.append([c * dp * dp / width - depth for c in cnt])
    json.dump([ts, etas], open(cache, "w"))
    return ts, etas


def window_integral(ts, etas, i0, period, weight):
    """(1/T) int_{t0}^{t0+T} weight(t) eta(x, t) dt at every column (None past the end)."""
    nb = len(etas[0])
    t0, dt = ts[i0], ts[1] - ts[0]
    acc = [0j] * nb

    def seg(ta, tb, ea, eb):
        wa, wb = weight(ta), weight(tb)
        for j in range(nb):
            acc[j] += 0.5 * (tb - ta) * (wa * ea[j] + wb * eb[j])

    i = i0
    while i + 1 < len(ts) and ts[i + 1] <= t0 + period:
        seg(ts[i], ts[i + 1], etas[i], etas[i + 1])
        i += 1
    if i + 1 >= len(ts):
        return None
    f = (t0 + period - ts[i]) / dt
    end = [a + f * (b - a) for a, b in zip(etas[i], etas[i + 1])]
    seg(ts[i], t0 + period, etas[i], end)
    return [a / period for a in acc]


def main():
    run, x0, x1 = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
    step = int(sys.argv[4]) if len(sys.argv) > 4 else 5
    js = json.load(open(run + ".json"))
    length_m, depth_m = 2.0, 0.3
    period = length_m / js["celerity_theory_m_s"]
    w, k = 2 * math.pi / period, 2 * math.pi / length_m
    ts, etas = column_levels(run, x0, x1, js["dp_m"], depth_m)
    nb = len(etas[0])
    xc = [x0 + (j + 0.5) * (x1 - x0) / nb for j in range(nb)]

    def one_per_wavelength(v):
        m = sum(v) / nb
        return m, 2 * sum((a - m) * cmath.exp(-1j * k * x) for a, x in zip(v, xc)) / nb

    print(f"# {run}: T {period:.4f} s, {nb} columns over x {x0}-{x1} m")
    print("t0_s mean_mm P1_mm P1_deg " + " ".join(f"a{n}_mm eps{n}_% eps{n}_deg" for n in (1, 2, 3)))
    for i0 in range(0, len(ts), step):
        mean = window_integral(ts, etas, i0, period, lambda t: 1.0)
        if mean is None:
            break
        m0, p1 = one_per_wavelength([v.real for v in mean])
        row = f"{ts[i0]:5.2f} {1e3 * m0:7.3f} {1e3 * abs(p1):6.3f} {math.degrees(cmath.phase(p1)):7.1f}"
        for n in (1, 2, 3):
            a = window_integral(ts, etas, i0, period, lambda t, n=n: 2 * cmath.exp(1j * n * w * t))
            m, p = one_per_wavelength([abs(v) for v in a])
            row += f"  {1e3 * m:7.3f} {100 * abs(p) / m:5.2f} {math.degrees(cmath.phase(p)):7.1f}"
        print(row)


if __name__ == "__main__":
    main()
