#!/bin/bash
# ./vsnav demo: the thesis's experiment (§3.5.6, Fig. 3.12) headless: simulator, detector,
# tracker, laser obstacles and navigator in one manager drive the robot round the box to
# the place of the reference photograph. Prints the timeline; writes results/demo/:
# trajectory.png (top-down, as Fig. 3.12), camera_NN_*.png (tracked corners green,
# estimated orange) at the key moments, run.json (everything measured).
#   ./vsnav demo [SCENARIO.yaml | route]
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT="$ROOT/results/demo"
SCENARIO="${1:-$ROOT/vs_nav_sim/scenarios/thesis.yaml}"
# ./vsnav demo route: room to room to room (issue 21), the three_rooms world's 3-waypoint
# route taught and sent through navigate_route; route.png: the rooms, the doors, the path
# coloured by waypoint, where each poster was lost (x) and found (o)
if [ "$SCENARIO" = route ]; then
  SCENARIO="$ROOT/vs_nav_sim/scenarios/route_three_rooms.yaml"
  OUT="$ROOT/results/demo_route"
fi
rm -rf "$OUT"
mkdir -p "$OUT"
echo "vsnav demo: $(basename "$SCENARIO" .yaml) in the simulator (headless, real time), writing $OUT"
/usr/bin/python3 "$ROOT/tools/nav_bench.py" "$SCENARIO" --runs 1 --out "$OUT/bench" --snapshots "$OUT" \
  | grep '^nav_bench: .* run ' || true
name=$(basename "$SCENARIO" .yaml)
run="$OUT/bench/runs/${name}_run00.json"
[ -s "$run" ] || { echo "vsnav demo: the run produced no result (see $OUT/bench/runs/)"; exit 1; }
cp "$run" "$OUT/run.json"
echo "timeline (s of sim time):"
/usr/bin/python3 "$ROOT/tools/nav_plot.py" "$run" "$OUT/bench/runs/${name}_run00_world.yaml" "$OUT/trajectory.png"
echo "wrote:"
for f in "$OUT"/trajectory.png "$OUT"/camera_*.png; do
  [ -s "$f" ] && printf '  %-44s %s\n' "${f#$ROOT/}" "$(du -h "$f" | cut -f1)"
done
/usr/bin/python3 - "$run" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
if r.get("route"):
    for k, g in enumerate(r["route"]):
        print("  waypoint %d (%s): %s%s" % (k, g["mode"], "reached" if g["reached"] else "NOT reached",
              "" if g["position_error"] is None else ", %.1f cm / %.2f deg by the ground truth at its hand-over" % (
                  100 * g["position_error"], g["heading_error_deg"])))
    print("result: %s, %d/%d waypoints, %d collisions" % (
        "ROUTE COMPLETED" if r["success"] else "FAILED (" + r.get("route_failure", r["behaviour"]) + ")",
        r["waypoints_reached"], r["waypoints"], len(r["collisions"])))
else:
    print("result: %s, final error %.1f cm / %.2f deg by the ground truth, %d collisions" % (
        "GOAL REACHED" if r["success"] else "FAILED (" + r["behaviour"] + ")", 100 * r["final_position_error"],
        r["final_heading_error_deg"], len(r["collisions"])))
sys.exit(0 if r["success"] else 1)
PY
