#!/bin/bash
# ./vsnav demo: the scripted drive through the thesis world (headless). Writes
# results/demo/: camera_frame.png, scan_topdown.png, demo.bag.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT="$ROOT/results/demo"
mkdir -p "$OUT"
rm -f "$OUT"/camera_frame.png "$OUT"/scan_topdown.png "$OUT"/demo.bag "$OUT"/demo.bag.active
echo "vsnav demo: scripted drive through the thesis world (headless), writing $OUT"
roslaunch --screen vs_nav_sim demo.launch out_dir:="$OUT" "$@" 2>&1 | grep -vE '^\s*$' | grep -E 'demo:|collision|ERROR|FATAL|Error' || true
missing=0
for f in camera_frame.png scan_topdown.png demo.bag; do
  if [ -s "$OUT/$f" ]; then
    printf '  %-18s %s\n' "$f" "$(du -h "$OUT/$f" | cut -f1)"
  else
    echo "  $f: MISSING"; missing=1
  fi
done
exit $missing
