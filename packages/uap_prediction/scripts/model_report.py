#!/usr/bin/env python3
"""Summarises the shipped models (packages/uap_prediction/models/*): members, parameters, training
time per member and in total, size on disk, and the metrics saved by
`uap eval-prediction --save LABEL` (models/<name>/metrics/LABEL.json), as Markdown on stdout."""
import glob
import json
import os
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "models")
rows, total_s, total_bytes, labels = [], 0.0, 0, set()
for d in sorted(glob.glob(os.path.join(root, "*", "model.yaml"))):
    d = os.path.dirname(d)
    name = os.path.basename(d)
    members = sorted(glob.glob(os.path.join(d, "member_*", "train.json")))
    tj = [json.load(open(m)) for m in members]
    secs = sum(t["train_seconds"] for t in tj)
    size = sum(os.path.getsize(os.path.join(p, f)) for p, _, fs in os.walk(d) for f in fs)
    total_s += secs
    total_bytes += size
    metrics = {}
    for m in glob.glob(os.path.join(d, "metrics", "*.json")):
        label = os.path.splitext(os.path.basename(m))[0]
        labels.add(label)
        metrics[label] = json.load(open(m))
    rows.append((name, tj, secs, size, metrics))

print("| model | members | parameters / member | train samples | epochs | training time (sum of members) [s] | size [KiB] |")
print("|---|---|---|---|---|---|---|")
for name, tj, secs, size, _ in rows:
    print(f"| {name} | {len(tj)} | {tj[0]['parameters'] if tj else '-'} | {tj[0]['train_samples'] if tj else '-'} | "
          f"{len(tj[0]['epochs']) if tj else '-'} | {secs:.0f} | {size / 1024:.0f} |")
print(f"\nTotal: {len(rows)} models, {sum(len(r[1]) for r in rows)} members, {total_s / 60:.1f} min of training "
      f"(sum over members; with --jobs 2 the wall time is about half), {total_bytes / 1024 / 1024:.2f} MiB on disk.\n")
keys = ["ade", "fde", "nll", "wade", "wfde", "wnll", "min_ade", "min_fde", "min_nll", "inside_1sigma", "inside_2sigma", "mode_entropy"]
for label in sorted(labels):
    print(f"Metrics `{label}` (`uap eval-prediction ... --save {label}`):\n")
    print("| model | M | K | samples | " + " | ".join(keys) + " |")
    print("|---|---|---|---|" + "---|" * len(keys))
    for name, _, _, _, metrics in rows:
        m = metrics.get(label)
        if m:
            print(f"| {name} | {m['members']} | {m['modes']} | {m['samples']} | " + " | ".join(f"{m[k]:.3f}" for k in keys) + " |")
    print()
