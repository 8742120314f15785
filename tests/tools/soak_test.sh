#!/usr/bin/env bash
# Soak (CTest label `slow`): 10 000 frames of scenes/bench/single.yaml through `berrysynth bench`;
# resident memory after frame 10 000 must be within 2 % of that after frame 1000 (no leak), and
# the peak under 1 GiB. Takes several minutes; `ctest -L slow` runs it.
set -euo pipefail
bin=$1
cd "$(dirname "$0")/../.."
json=$("$bin" bench scenes/bench/single.yaml -n 10000 --json)
echo "$json"
python3 - "$json" <<'PY'
import json, sys
r = json.loads(sys.argv[1])
a, b = r["rss_mib_after_frame"]["1000"], r["rss_mib_after_frame"]["10000"]
print(f"resident after frame 1000: {a:.1f} MiB, after 10000: {b:.1f} MiB ({100 * (b - a) / a:+.2f} %), peak {r['peak_rss_mib']:.0f} MiB")
ok = abs(b - a) <= 0.02 * a and r["peak_rss_mib"] <= 1024
sys.exit(0 if ok else 1)
PY
