#!/usr/bin/env python3
"""Flight-fidelity figures (docs/fidelity/README.md) from the runs' timeseries.csv, as SVG: the current
adaptation stage ("after") beside the one at commit fcfc744 ("before").

Usage: make_figures.py RUNS_DIR OUT_DIR
RUNS_DIR holds the runs named below (made with `tandem run ... --runs-dir RUNS_DIR --name NAME`,
see docs/fidelity/README.md for the commands). Only the Python standard library is used.
"""
import csv, math, os, sys

def load(path):
    with open(path) as f:
        r = csv.reader(f); h = next(r); cols = {k: [] for k in h}
        for row in r:
            for k, v in zip(h, row): cols[k].append(float(v))
    return cols

COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"]

class Panel:
    def __init__(self, title, xlabel, ylabel, xlim, ylim, hlines=(), vlines=(), equal=False):
        self.title, self.xlabel, self.ylabel, self.xlim, self.ylim = title, xlabel, ylabel, xlim, ylim
        self.hlines, self.vlines, self.series, self.rects, self.equal = hlines, vlines, [], [], equal
    def line(self, xs, ys, label, color, width=1.2, dash=None):
        self.series.append((xs, ys, label, color, width, dash))
    def rect(self, x0, y0, x1, y1, label):
        self.rects.append((x0, y0, x1, y1, label))

def render(panels, path, cols=2, w=520, h=300):
    rows = math.ceil(len(panels) / cols)
    W, H = cols * w, rows * h
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="11">',
           f'<rect width="{W}" height="{H}" fill="white"/>']
    for i, p in enumerate(panels):
        ox, oy = (i % cols) * w, (i // cols) * h
        L, R, T, B = ox + 55, ox + w - 15, oy + 25, oy + h - 40
        (x0, x1), (y0, y1) = p.xlim, p.ylim
        X = lambda x: L + (x - x0) / (x1 - x0) * (R - L)
        Y = lambda y: B - (y - y0) / (y1 - y0) * (B - T)
        out.append(f'<text x="{(L + R) / 2}" y="{oy + 16}" text-anchor="middle" font-size="12">{p.title}</text>')
        out.append(f'<rect x="{L}" y="{T}" width="{R - L}" height="{B - T}" fill="none" stroke="#444"/>')
        for k in range(6):
            xv = x0 + (x1 - x0) * k / 5; yv = y0 + (y1 - y0) * k / 5
            out.append(f'<text x="{X(xv)}" y="{B + 14}" text-anchor="middle">{xv:g}</text>')
            out.append(f'<text x="{L - 4}" y="{Y(yv) + 4}" text-anchor="end">{yv:.3g}</text>')
            out.append(f'<line x1="{L}" x2="{R}" y1="{Y(yv)}" y2="{Y(yv)}" stroke="#eee"/>')
        out.append(f'<text x="{(L + R) / 2}" y="{B + 30}" text-anchor="middle">{p.xlabel}</text>')
        out.append(f'<text x="{ox + 12}" y="{(T + B) / 2}" text-anchor="middle" transform="rotate(-90 {ox + 12} {(T + B) / 2})">{p.ylabel}</text>')
        for (rx0, ry0, rx1, ry1, lab) in p.rects:
            out.append(f'<rect x="{X(rx0)}" y="{Y(ry1)}" width="{X(rx1) - X(rx0)}" height="{Y(ry0) - Y(ry1)}" fill="#ccc" stroke="#888"/>')
            out.append(f'<text x="{(X(rx0) + X(rx1)) / 2}" y="{(Y(ry0) + Y(ry1)) / 2}" text-anchor="middle">{lab}</text>')
        for yv in p.hlines:
            out.append(f'<line x1="{L}" x2="{R}" y1="{Y(yv)}" y2="{Y(yv)}" stroke="#888" stroke-dasharray="4 3"/>')
        for xv in p.vlines:
            out.append(f'<line x1="{X(xv)}" x2="{X(xv)}" y1="{T}" y2="{B}" stroke="#c88" stroke-dasharray="4 3"/>')
        for j, (xs, ys, lab, col, wd, dash) in enumerate(p.series):
            # NaN breaks the line (gaps), values outside the y range are drawn on the frame.
            runs, cur = [], []
            for a, b in zip(xs, ys):
                if not (x0 <= a <= x1): continue
                if math.isnan(b):
                    if cur: runs.append(cur); cur = []
                    continue
                cur.append((X(a), min(max(Y(b), T), B)))
            if cur: runs.append(cur)
            da = f' stroke-dasharray="{dash}"' if dash else ""
            n_all = sum(len(q) for q in runs)
            stride = max(1, n_all // 1200)
            for q in runs:
                d = " ".join(f"{a:.1f},{b:.1f}" for a, b in (q[::stride] + q[-1:]))
                out.append(f'<polyline points="{d}" fill="none" stroke="{col}" stroke-width="{wd}"{da}/>')
            out.append(f'<line x1="{L + 8}" x2="{L + 28}" y1="{T + 12 + 14 * j}" y2="{T + 12 + 14 * j}" stroke="{col}" stroke-width="2"{da}/>')
            out.append(f'<text x="{L + 32}" y="{T + 16 + 14 * j}">{lab}</text>')
    out.append("</svg>")
    open(path, "w").write("\n".join(out))

def main(runs, out):
    os.makedirs(out, exist_ok=True)
    r = {n: load(os.path.join(runs, n, "timeseries.csv")) for n in
         ["heli-before", "heli-after", "kin", "heli-after-kg05", "kin-kg05", "city-before-heli", "city-before-kin", "city-heli", "city-kin"]
         if os.path.exists(os.path.join(runs, n, "timeseries.csv"))}
    wind = (37.5, 120.0, 190.0)
    # 1. distance d, helicopters before/after and kinematic vehicles.
    ps = []
    for name, title in [("heli-before", "helicopters, before (fcfc744)"), ("heli-after", "helicopters, after"), ("kin", "kinematic vehicles (unchanged)")]:
        p = Panel(f"d, figure-eight: {title}", "t [s]", "d [m]", (0, 240), (2, 6.5), hlines=(3, 5), vlines=wind)
        c = r[name]; p.line(c["t_s"], c["d_m"], "d", COLORS[0])
        p.line(c["t_s"], [2.2 if a > 0 else float("nan") for a in c["active_obstacles"]], "task 1 active", COLORS[1], 3)
        ps.append(p)
    render(ps, os.path.join(out, "distance_band.svg"), cols=3, w=420)
    # 2. velocity tracking, vehicle 1, x and y, before/after.
    ps = []
    for name, title in [("heli-before", "before"), ("heli-after", "after")]:
        c = r[name]
        for ax in "xy":
            p = Panel(f"vehicle 1 v_{ax}, helicopters {title}", "t [s]", f"v_{ax} [m/s]", (100, 170), (-0.8, 0.8), vlines=(120,))
            p.line(c["t_s"], c[f"v1_cmd_v{ax}_m_s"], "commanded", COLORS[0])
            p.line(c["t_s"], c[f"v1_v{ax}_m_s"], "actual", COLORS[1], dash="5 3")
            ps.append(p)
    render(ps, os.path.join(out, "velocity_tracking.svg"), cols=2)
    # 3. load share, paper gains and k_gamma1_1 = 0.05.
    ps = []
    for names, title in [(("heli-before", "heli-after", "kin"), "k_gamma1_1 = 0.01 (paper)"), (("heli-after-kg05", "kin-kg05"), "k_gamma1_1 = 0.05 (variant)")]:
        p = Panel(f"share f1/(f1+f2), {title}", "t [s]", "share", (20, 240), (0.3, 0.75), hlines=(0.5, 2 / 3), vlines=wind)
        for j, n in enumerate(names):
            if n in r: p.line(r[n]["t_s"], r[n]["share1"], n, COLORS[j])
        ps.append(p)
    render(ps, os.path.join(out, "load_share.svg"), cols=2)
    # 4. city, top view.
    ps = []
    for n, title in [("city-before-heli", "before: helicopters, fcfc744's city.json"), ("city-heli", "after: helicopters"),
                     ("city-before-kin", "before: kinematic, fcfc744's city.json"), ("city-kin", "after: kinematic")]:
        if n not in r: continue
        c = r[n]
        p = Panel(f"city, top view, {title}", "y [m]", "x [m]", (-5, 105), (-12, 22))
        blds = [(20, -12, 40, -2), (55, 12, 75, 22)] if "before" in n else [(20, -9, 40, 1), (55, 7.5, 75, 17.5)]
        for (a, b, cc, d) in blds: p.rect(a, b, cc, d, "building")
        p.line(c["ref_y_m"], c["ref_x_m"], "reference", "#2ca02c", 1, "3 2")
        p.line(c["payload_y_m"], c["payload_x_m"], "payload", COLORS[2], 1.5)
        p.line(c["v1_y_m"], c["v1_x_m"], "vehicle 1", COLORS[0], 1, "6 2 1 2")
        p.line(c["v2_y_m"], c["v2_x_m"], "vehicle 2", COLORS[1], 1, "6 2 1 2")
        ps.append(p)
    render(ps, os.path.join(out, "city.svg"), cols=2)

if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
