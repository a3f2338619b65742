#!/usr/bin/env python3
"""Checks the trace of one run in a study's report.html against the run's timeseries.csv:
its rows (all of the file's when it has at most 1000, else the smallest and largest value of each
channel in buckets of ceil(rows / 500) rows), that every channel keeps its peaks (its smallest and
largest value equal the file's, to the page's 1e-4 and 6 significant digits), that distance rises, and the rail joints:
usage check_report_trace.py REPORT_HTML RUN_DIR RUN_ID [LEFT_JOINTS RIGHT_JOINTS], each joint list
comma-separated ft (the leading ones; compared to 1e-4)."""
import csv
import json
import math
import sys


def main():
    html, run_dir, run_id = sys.argv[1:4]
    page = open(html, encoding="utf-8").read()
    start = page.index("window.SIMCAR_TRACES=") + len("window.SIMCAR_TRACES=")
    end = page.index(";</script>", start)
    traces = json.loads(page[start:end].replace("<\\/", "</"))
    if run_id not in traces:
        sys.exit(f"no trace of run {run_id} in {html}")
    t = traces[run_id]
    with open(f"{run_dir}/timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    n = len(rows)
    bucket = 1 if n <= 1000 else math.ceil(n / 500)
    if t["rows"] != n or t["bucket"] != bucket:
        sys.exit(f"trace of {run_id}: rows {t['rows']}, bucket {t['bucket']}; timeseries.csv: {n} rows, bucket {bucket}")
    want = n if bucket == 1 else 2 * (n // bucket) + (1 if n % bucket == 1 else 2 if n % bucket else 0)
    for name, values in zip(t["columns"], t["values"]):
        if len(values) != want:
            sys.exit(f"{run_id} {name}: {len(values)} values in the page, {want} expected")
        col = [round(float(r[header.index(name)]) * 1e4) / 1e4 for r in rows]
        tol = lambda v: 1.5e-4 + 1e-5 * abs(v)  # the page's 1e-4 and 6 significant digits
        if abs(max(values) - max(col)) > tol(max(col)) or abs(min(values) - min(col)) > tol(min(col)):
            sys.exit(f"{run_id} {name}: the page's range {min(values)} to {max(values)}, the file's {min(col)} to {max(col)}")
    d = t["values"][t["columns"].index("distance_ft")]
    if any(b < a for a, b in zip(d, d[1:])):
        sys.exit(f"{run_id}: distance does not rise in the page's trace")
    if len(sys.argv) > 5:
        for side, arg in (("left", sys.argv[4]), ("right", sys.argv[5])):
            lead = [float(v) for v in arg.split(",")]
            got = (t["joints"] or {}).get(side, [])
            if len(got) < len(lead) or any(abs(a - b) > 1e-4 for a, b in zip(got, lead)):
                sys.exit(f"{run_id}: joints of the {side} rail {got[:len(lead) + 2]}, expected to begin {lead}")
            if got and (got[0] < d[0] - 1e-4 or got[-1] > d[-1] + 1e-4):
                sys.exit(f"{run_id}: joints of the {side} rail outside the trace's {d[0]} to {d[-1]} ft")
    print(f"trace of {run_id}: {n} rows as {want} (bucket {bucket}), every channel's peaks kept; "
          f"joints left {(t['joints'] or {}).get('left')}, right {(t['joints'] or {}).get('right')}")


if __name__ == "__main__":
    main()
