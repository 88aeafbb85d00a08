#!/bin/bash
# run_fuzz.sh NAME CLASSNAME OUT_DIR SECONDS RESULT_XML SEED_DIR -- CLANG_ARGS...
# Builds a libFuzzer target with clang (address + undefined behaviour sanitizers) from the
# .cpp files among CLANG_ARGS (the other arguments: -I, -D, -l flags, given to every compile
# and to the link), runs it for SECONDS from OUT_DIR/corpus (seeded once from SEED_DIR's files
# when SEED_DIR is not "-"), and writes a JUnit result: a crash, a sanitizer report or a
# failed build is a failure. The build is kept in OUT_DIR and redone when a source, or a
# header under one of the -I folders inside this repository, is newer.
set -u
name=$1; classname=$2; out=$3; secs=$4; xml=$5; seeds=$6
shift 6
[ "${1:-}" = "--" ] && shift
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
sources=(); flags=(); heads=()
for a in "$@"; do
  case "$a" in
    *.cpp) sources+=("$a") ;;
    -I"$root"*) flags+=("$a"); heads+=("${a#-I}") ;;
    *) flags+=("$a") ;;
  esac
done
mkdir -p "$out" "$(dirname "$xml")"
log="$out/fuzz.log"
bin="$out/$name"
status=0; message=""
stale=1
if [ -x "$bin" ]; then
  stale=0
  for f in "${sources[@]}" $(find "${heads[@]}" -name '*.h' 2>/dev/null); do
    [ "$f" -nt "$bin" ] && { stale=1; break; }
  done
fi
if [ $stale -eq 1 ]; then
  # one object per source, two compiles at a time (the machine's two cores), then the link
  cflags=(-std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          -Wno-unused-command-line-argument)
  mkdir -p "$out/obj"
  rm -f "$out"/obj/*.o
  : >"$log"
  if ! printf '%s\n' "${sources[@]}" | xargs -P 2 -I{} sh -c \
         'clang++ "$@" -c "{}" -o "'"$out"'/obj/$(basename "{}" .cpp).o"' _ "${cflags[@]}" "${flags[@]}" >>"$log" 2>&1 ||
     ! clang++ "${cflags[@]}" "$out"/obj/*.o "${flags[@]}" -o "$bin" >>"$log" 2>&1; then
    status=1; message="the fuzz target did not build (see $log)"
  fi
fi
if [ $status -eq 0 ]; then
  mkdir -p "$out/corpus"
  if [ "$seeds" != "-" ] && [ -z "$(ls -A "$out/corpus")" ]; then cp "$seeds"/* "$out/corpus/" 2>/dev/null; fi
  if ! "$bin" -max_total_time="$secs" -max_len=8192 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
       "$out/corpus" >"$log" 2>&1; then
    status=1; message="crash or sanitizer report (see $log)"
  fi
fi
runs=$(grep -oE 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -oE '[0-9]+$' || echo 0)
echo "$name: ${runs:-0} inputs in ${secs} s, $([ $status -eq 0 ] && echo ok || echo FAILED: $message)"
{
  echo '<?xml version="1.0" encoding="UTF-8"?>'
  echo "<testsuite name=\"fuzz\" tests=\"1\" failures=\"$status\" errors=\"0\">"
  echo "  <testcase classname=\"$classname\" name=\"$name\">"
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
