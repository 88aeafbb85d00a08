#!/bin/bash
# run_fuzz.sh SRC_DIR BUILD_DIR SECONDS RESULT_XML
# Builds the libFuzzer target over the obstacle core with clang (address + undefined
# behaviour sanitizers), runs it for SECONDS, and writes a JUnit result: a crash, a
# sanitizer report or a failed build is a failure.
set -u
src=$1; out=$2; secs=$3; xml=$4
mkdir -p "$out" "$(dirname "$xml")"
log="$out/fuzz.log"
bin="$out/fuzz_pipeline"
status=0; message=""
sources=("$src"/src/core/*.cpp "$src"/test/fuzz/fuzz_pipeline.cpp)
common="$src/../vs_nav_common/include"  # vs_nav_common/pose2d.h
newest=$(ls -t "${sources[@]}" "$src"/include/vs_nav_obstacles/*.h "$common"/vs_nav_common/*.h 2>/dev/null | head -n1)
if [ ! -x "$bin" ] || [ "$newest" -nt "$bin" ]; then
  # one object per source, two compiles at a time (the machine's two cores), then the link
  flags=(-std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  mkdir -p "$out/obj"
  rm -f "$out"/obj/*.o
  : >"$log"
  if ! printf '%s\n' "${sources[@]}" | xargs -P 2 -I{} sh -c \
         'clang++ "$@" -c "{}" -o "'"$out"'/obj/$(basename "{}" .cpp).o"' _ "${flags[@]}" \
         -I"$src/include" -I"$common" -I/usr/include/eigen3 >>"$log" 2>&1 ||
     ! clang++ "${flags[@]}" "$out"/obj/*.o -o "$bin" >>"$log" 2>&1; then
    status=1; message="the fuzz target did not build (see $log)"
  fi
fi
if [ $status -eq 0 ]; then
  mkdir -p "$out/corpus"
  if ! "$bin" -max_total_time="$secs" -max_len=8192 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       "$out/corpus" >"$log" 2>&1; then
    status=1; message="crash or sanitizer report (see $log)"
  fi
fi
runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo 0)
echo "fuzz_pipeline: ${runs:-0} inputs in ${secs} s, $([ $status -eq 0 ] && echo ok || echo FAILED: $message)"
{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo "<testsuite name=\"fuzz\" tests=\"1\" failures=\"$status\" errors=\"0\">"
  echo "  <testcase classname=\"vs_nav_obstacles.fuzz\" name=\"obstacles_pipeline\">"
  echo "    <system-out>${runs:-0} inputs in ${secs} s</system-out>"
  if [ $status -ne 0 ]; then
    echo "    <failure message=\"$message\"><![CDATA["
    tail -n 40 "$log" | sed 's/]]>/]] >/g'
    echo "    ]]></failure>"
  fi
  echo "  </testcase>"
  echo "</testsuite>"
} > "$xml"
exit 0
