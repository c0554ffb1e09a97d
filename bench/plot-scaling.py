#!/usr/bin/env python3
"""The scaling study's table and plot (docs/benchmarks.md) from carepath-bench's JSON (standard library only).

  taskset -c 1 build/bin/carepath-bench --benchmark_filter='Home|Path100' --benchmark_repetitions=3 \
      --benchmark_report_aggregates_only=true --benchmark_out=scaling.json --benchmark_out_format=json
  python3 bench/plot-scaling.py scaling.json docs/figures/scaling.svg   # prints the Markdown table
"""
import json
import math
import sys

UNIT = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}
SERIES = [  # (benchmark, extra filter, label, unit to report in)
    ("BM_SynthesiseHome", "pf:0", "synthesis, Pf = 0 (as generated)", "us"),
    ("BM_SynthesiseHome", "pf:1", "synthesis, Pf = (1-Ps)/3", "us"),
    ("BM_MissionOrderHome", "", "mission order, 7 tasks", "us"),
    ("BM_SimulatedStepHome", "", "one simulated step", "us"),
    ("BM_ValidatePath100Moves", "", "validation, 100 moves", "us"),
]
LAYOUTS = {"layout:0": "grid", "layout:1": "corridor-rooms"}


def medians(path):
    with open(path) as f:
        data = json.load(f)
    out = {}
    for b in data["benchmarks"]:
        if b.get("aggregate_name", "median") != "median" or b.get("error_occurred"):
            continue
        name = b["run_name"]
        seconds = b["real_time"] * UNIT[b["time_unit"]]
        if name.startswith("BM_SimulatedStepHome"):
            seconds = b["seconds_per_step"]
        out[name] = seconds
    return out, data["context"]


def rows(values):
    table = []
    for bench, extra, label, unit in SERIES:
        for layout, layout_name in LAYOUTS.items():
            points = []
            for nodes in (100, 1000, 10000):
                for name, seconds in values.items():
                    parts = name.split("/")
                    if parts[0] == bench and f"nodes:{nodes}" in parts and layout in parts and (not extra or extra in parts):
                        points.append((nodes, seconds))
            if points:
                table.append((f"{label} ({layout_name})", unit, points))
    return table


def svg(table, path):
    w, h, left, top, pw, ph = 1000, 460, 70, 40, 520, 360
    xs = [math.log10(n) for n in (100, 1000, 10000)]
    ys = [math.log10(s) for _, _, pts in table for _, s in pts]
    y0, y1 = math.floor(min(ys)), math.ceil(max(ys))
    fx = lambda n: left + (math.log10(n) - 2) / 2 * pw
    fy = lambda s: top + (y1 - math.log10(s)) / (y1 - y0) * ph
    colours = ["#0072b2", "#0072b2", "#d55e00", "#d55e00", "#009e73", "#009e73", "#cc79a7", "#cc79a7", "#e69f00", "#e69f00"]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" '
           'font-family="DejaVu Sans, Arial, sans-serif" font-size="12"><rect width="100%" height="100%" fill="white"/>',
           f'<text x="{left}" y="22" font-size="14">carepath on generated homes: time against the number of nodes (log-log, medians of 3)</text>']
    for e in range(y0, y1 + 1):
        y = fy(10 ** e)
        label = {-9: "1 ns", -8: "10 ns", -7: "100 ns", -6: "1 µs", -5: "10 µs", -4: "100 µs", -3: "1 ms", -2: "10 ms",
                 -1: "100 ms", 0: "1 s"}.get(e, f"1e{e} s")
        out.append(f'<line x1="{left}" y1="{y:.1f}" x2="{left + pw}" y2="{y:.1f}" stroke="#ddd"/>'
                   f'<text x="{left - 6}" y="{y + 4:.1f}" text-anchor="end">{label}</text>')
    for n in (100, 1000, 10000):
        out.append(f'<text x="{fx(n):.1f}" y="{top + ph + 18}" text-anchor="middle">{n}</text>')
    out.append(f'<text x="{left + pw / 2}" y="{top + ph + 38}" text-anchor="middle">nodes</text>')
    out.append(f'<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#888"/>')
    for i, (label, _, pts) in enumerate(table):
        c = colours[i % len(colours)]
        dash = ' stroke-dasharray="6 4"' if "corridor" in label else ""
        poly = " ".join(f"{fx(n):.1f},{fy(s):.1f}" for n, s in pts)
        out.append(f'<polyline points="{poly}" fill="none" stroke="{c}" stroke-width="2"{dash}/>')
        for n, s in pts:
            out.append(f'<circle cx="{fx(n):.1f}" cy="{fy(s):.1f}" r="3" fill="{c}"/>')
        ly = top + 10 + 22 * i
        out.append(f'<line x1="{left + pw + 16}" y1="{ly}" x2="{left + pw + 40}" y2="{ly}" stroke="{c}" stroke-width="2"{dash}/>'
                   f'<text x="{left + pw + 46}" y="{ly + 4}">{label}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def readable(seconds):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6), ("ns", 1e-9)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds:.3g} s"


def main():
    values, context = medians(sys.argv[1])
    table = rows(values)
    print(f"load average {context.get('load_avg')}, {context.get('num_cpus')} CPUs at {context.get('mhz_per_cpu')} MHz\n")
    print("| measure (layout) | 100 nodes | 1,000 nodes | 10,000 nodes |")
    print("| --- | ---: | ---: | ---: |")
    for label, unit, pts in table:
        cells = {n: readable(s) for n, s in pts}
        print(f"| {label} | " + " | ".join(cells.get(n, "—") for n in (100, 1000, 10000)) + " |")
    if len(sys.argv) > 2:
        svg(table, sys.argv[2])


if __name__ == "__main__":
    main()
