"""Two runs' report.json side by side: the same summary counts, the same status per feature,
and volumes within a relative tolerance (default 1e-6). Exit 1 with the differences.

    python tools/compare_reports.py out/report.json out-debian13/report.json
"""

import argparse
import json
import sys


def differences(a, b, rel=1e-6):
    """The ways report `b` differs from report `a`, as lines (none: they agree)."""
    out = []
    for k in sorted(set(a["summary"]) | set(b["summary"])):
        va, vb = a["summary"].get(k), b["summary"].get(k)
        if isinstance(va, float) and isinstance(vb, float):
            if abs(va - vb) > rel * max(abs(va), abs(vb), 1e-12):
                out.append(f"summary {k}: {va} != {vb}")
        elif va != vb:
            out.append(f"summary {k}: {va} != {vb}")
    ea = {e["id"]: e for e in a["buildings"]}
    eb = {e["id"]: e for e in b["buildings"]}
    for fid in sorted(set(ea) ^ set(eb)):
        out.append(f"{fid}: only in {'the first' if fid in ea else 'the second'}")
    for fid in sorted(set(ea) & set(eb)):
        x, y = ea[fid], eb[fid]
        if x["status"] != y["status"]:
            out.append(f"{fid}: {x['status']} != {y['status']}")
        va, vb = x.get("volume_m3") or 0.0, y.get("volume_m3") or 0.0
        if abs(va - vb) > rel * max(abs(va), abs(vb), 1e-12):
            out.append(f"{fid}: volume {va} != {vb} m3")
    return out


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("first")
    p.add_argument("second")
    p.add_argument("--rel", type=float, default=1e-6)
    args = p.parse_args(argv)
    with open(args.first) as f:
        a = json.load(f)
    with open(args.second) as f:
        b = json.load(f)
    diff = differences(a, b, args.rel)
    for line in diff[:50]:
        print(line)
    n = len(a["buildings"])
    print(
        f"{len(diff)} differences over {n} features "
        f"({args.first} vs {args.second}, volumes within {args.rel:g})"
    )
    return 1 if diff else 0


if __name__ == "__main__":
    sys.exit(main())
