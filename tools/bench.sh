#!/bin/bash
# ./vsnav bench WHAT: benchmarks print figures, they assert nothing.
#   sim        the simulator: core real-time factor per sensor set, ms per image, us per
#              scan, then the ROS node itself at full speed with subscribers on every topic
#   perception detection (ms per stage, success and corner error over rendered views,
#              2-point vs 4-point), RANSAC hypotheses to success, ESM tracking ["natural": only the posters never tuned on, with and without the appearance check]
#   features   the thesis's feature study (§1.5.1-1.5.2): SIFT, ORB, BRISK, AKAZE, KAZE,
#              MSER (SURF, BRIEF, FREAK: not in Debian's OpenCV) on graf1->graf3 and the poster's scale / viewpoint / blur
#              sequences: ms per frame, us per keypoint, true matches and their share, the
#              pipeline's detections (--features a,b --out DIR for a CSV)
#   obstacles  the laser obstacle pipeline: us per stage and per scan on simulated scans
#              (683/1081/1441 beams), accuracy against the true geometry, and real SICK
#              scans from Debian's mrpt-common
#   control    the navigator in the closed-loop kinematic harness over hundreds of random
#              start poses and obstacle placements: success, collisions, final errors,
#              clearance, path length, smoothness, us per control cycle
#   spherical  spherical IBVS (§3.6): the Appendix C camera cases, conventional vs modified
#              frame, the mobile-robot laws and the switching scheme; CSVs into
#              results/spherical/, plots into docs/img/sibvs_*.png
#   vo         stereo visual odometry on simulated runs of 20 m and more: drift (evo's RPE
#              per metre, evo from PyPI into .build/venv) beside the wheel odometry of the
#              same runs, ms per stereo pair on one core; results/vo/ (TUM files, summary.md)
#   nav        the scenario benchmark: every run of every scenario (default: all in
#              vs_nav_sim/scenarios/) through navigate.launch, scored against the ground
#              truth into results/nav/ (runs.csv, summary.md); nav [SCENARIO|DIR...] [--runs N]
#              [--jobs N] [--shard i/N] (docs/benchmark.md: many runs, shards on a cluster)
#   merge      the outputs of nav --shard i/N into one, as the sequential run's (no build,
#              no ROS): merge --out DIR [--partial] SHARD_DIR...
#   soak       an hour of sim time (--minutes N) of one route driven lap after lap in one
#              world through one navigate.launch, nothing restarted (default the loop
#              vs_nav_sim/scenarios/route_loop.yaml): every lap scored against the ground
#              truth; RSS, CPU and threads of every process sampled once a minute of wall
#              time; the image-to-command latency's percentiles per 10 min of sim time; each
#              process's RSS growth after a 5 min warm-up against 20 MB/hour; results/soak/
#              (summary.md, samples.csv, latency.csv, laps.csv): soak [--minutes N]
#              [--scenario FILE] [--out DIR] (--help; docs/benchmark.md, "Soak")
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
  obstacles)
    "$BIN/vs_nav_obstacles/bench_obstacles" "$ROOT/vs_nav_sim/worlds"
    echo
    echo "real SICK LMS scans (361 beams, 180 deg, 80 m) from mrpt-common's datasets:"
    tmp=$(mktemp -d)
    for f in "2006-01ENE-21-SENA_Telecom Faculty_one_loop_only" localization_demo; do
      "$BIN/vs_nav_obstacles/rawlog_to_scans" "/usr/share/mrpt/datasets/$f.rawlog" "$tmp/s.txt" 2>/dev/null
      printf '  %-50s ' "$f:"
      "$BIN/vs_nav_obstacles/obstacles_offline" --scans "$tmp/s.txt" --out "$tmp/s.json" 2>&1 | sed 's/^obstacles_offline: //; s/, wrote.*//'
    done
    rm -rf "$tmp"
    ;;
  perception)
    shift
    "$BIN/vs_nav_perception/bench_perception" "$@"
    ;;
  features)
    shift
    "$BIN/vs_nav_perception/bench_features" "$@"
    ;;
  control)
    shift
    "$BIN/vs_nav_control/bench_control" "$@"
    ;;
  spherical)
    mkdir -p "$ROOT/results/spherical"
    "$BIN/vs_nav_control/spherical_cases" "$ROOT/results/spherical"
    /usr/bin/python3 "$ROOT/tools/plot_spherical.py" "$ROOT/results/spherical" "$ROOT/docs/img"
    ;;
  vo)
    shift
    /usr/bin/python3 "$ROOT/tools/vo_bench.py" "$@"
    ;;
  nav)
    shift
    /usr/bin/python3 "$ROOT/tools/nav_bench.py" "$@"
    ;;
  merge)
    shift
    /usr/bin/python3 "$ROOT/tools/nav_merge.py" "$@"
    ;;
  soak)
    shift
    /usr/bin/python3 "$ROOT/tools/soak_bench.py" "$@"
    ;;
  -h|--help)
    sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
  "")
    echo "usage: ./vsnav bench {sim|obstacles|perception|features|control|spherical|vo|nav|merge|soak} (--help)" >&2; exit 2 ;;
  *)
    echo "vsnav bench: unknown benchmark '$what' (available: sim, obstacles, perception, features, control, spherical, vo, nav, merge, soak)" >&2; exit 2 ;;
esac
