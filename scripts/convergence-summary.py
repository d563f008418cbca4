#!/usr/bin/env python3
"""convergence-summary.py CSV [CSV...] - one line per algorithm of `caustic bench convergence`
CSVs: its last row (seconds, spp, relMSE) and the first time its relMSE reached 0.05 and 0.01
(a dash where it never did), as a markdown table for docs/accuracy.md."""
import csv
import sys

print("| scene | algorithm | seconds | spp | relMSE at the end | time to 0.05 | time to 0.01 |")
print("|---|---|---|---|---|---|---|")
for path in sys.argv[1:]:
    scene = path.split("/")[-1].replace("conv-", "").replace(".csv", "")
    rows = {}
    for r in csv.DictReader(open(path)):
        rows.setdefault(r["algorithm"], []).append(r)
    for algo, rs in rows.items():
        last = rs[-1]
        def reach(th):
            for r in rs:
                if float(r["relmse"]) <= th:
                    return "%.3g s" % float(r["seconds"])
            return "-"
        print("| %s | %s | %.2f | %s | %.4g | %s | %s |" % (scene, algo, float(last["seconds"]), last["spp"],
                                                        float(last["relmse"]), reach(0.05), reach(0.01)))
