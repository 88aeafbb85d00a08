#!/bin/bash
# record_bag.sh OUT.bag TOPIC... : rosbag record into OUT.bag, creating its directory.
set -e
out=$1; shift
mkdir -p "$(dirname "$out")"
exec rosbag record --lz4 -O "$out" "$@"
