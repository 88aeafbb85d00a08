#!/bin/bash
# ./vsnav bench WHAT: benchmarks print figures, they assert nothing.
#   sim   the simulator: core real-time factor per sensor set, ms per image, us per scan,
#         then the ROS node itself at full speed with subscribers on every sensor topic
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BIN="$ROOT/.build/devel/lib"
what=${1:-}
case "$what" in
  sim)
    "$BIN/vs_nav_sim/bench_sim" "$ROOT/vs_nav_sim/worlds" "${2:-10}"
    echo
    echo "simulator node (thesis world, rate_factor 0 = as fast as possible, every sensor topic subscribed):"
    roslaunch vs_nav_sim bench_node.launch 2>&1 | grep -E '^bench:' | sed 's/^bench: /  /'
    ;;
  ""|-h|--help)
    echo "usage: ./vsnav bench sim"; exit 2 ;;
  *)
    echo "vsnav bench: unknown benchmark '$what' (available: sim)" >&2; exit 2 ;;
esac
