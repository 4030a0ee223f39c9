#!/usr/bin/env bash
# Runs one libFuzzer harness for a bounded time and prints one progress line:
#   tests/fuzz/run.sh NAME SECONDS test|fuzz
# test: a fresh scratch corpus each run (make test); fuzz: $BUILD/fuzz/corpus/NAME grows from run to
# run (make fuzz). Seeds: tests/fuzz/corpus/NAME and the harness's extra seed directories below (read
# only). A crash, an invariant broken, a timeout or a leak fails (exit 1) and names the reproducer to
# keep under tests/fuzz/regressions/NAME/. Exit 2 for bad usage.
set -u
[ $# -eq 3 ] && [[ $2 =~ ^[0-9]+$ ]] && [[ $3 =~ ^(test|fuzz)$ ]] || { echo "usage: $0 NAME SECONDS test|fuzz" >&2; exit 2; }
name=$1 seconds=$2 mode=$3
build=${BUILD:-build}
bin=$build/fuzz/bin/fuzz_$name
[ -x "$bin" ] || { echo "fuzz $name: no harness $bin (make $bin)" >&2; exit 2; }

# per harness: extra seed directories and libFuzzer options
seeds=(tests/fuzz/corpus/"$name")
opts=(-max_len=4096 -timeout=10)
case $name in
  taskfile) seeds+=(host/tasks); opts=(-max_len=8192 -timeout=10 -dict=tests/fuzz/taskfile.dict) ;;
  urdf) seeds+=(firmware/robots tests/urdfgen/good tests/urdfgen/bad); opts=(-max_len=8192 -timeout=10 -dict=tests/fuzz/urdf.dict) ;;
  app) opts=(-max_len=1024 -timeout=10) ;;
esac

existing=()
for d in "${seeds[@]}"; do [ -d "$d" ] && existing+=("$d"); done

out=$build/fuzz/$mode/$name
if [ "$mode" = test ]; then corpus=$out/corpus; rm -rf "$corpus"; else corpus=$build/fuzz/corpus/$name; fi
mkdir -p "$corpus" "$out/artifacts"
rm -f "$out"/artifacts/*
log=$out/fuzz.log
start=$(date +%s)
"$bin" "${opts[@]}" -max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="$out/artifacts/" \
  "$corpus" "${existing[@]}" >"$log" 2>&1
rc=$?
took=$(($(date +%s) - start))

# libFuzzer's last status line: "#RUNS ... cov: C ft: F corp: N/SIZE ... exec/s: E ..."
last=$(grep -E '^#[0-9]+' "$log" | grep ' cov: ' | tail -n 1)
runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")
ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")
corp=$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$last")
printf 'fuzz %s: %s runs in %s s (%s/s), cov %s, ft %s, corpus %s\n' "$name" "${runs:-?}" "$took" "${rate:-?}" \
  "${cov:-?}" "${ft:-?}" "${corp:-?}"
if [ $rc -ne 0 ]; then
  grep -v '^#[0-9]' "$log" | tail -n 60
  for a in "$out"/artifacts/*; do
    [ -e "$a" ] && echo "fuzz $name: reproducer $a: keep it as tests/fuzz/regressions/$name/<what-it-shows>"
  done
  echo "fuzz $name: FAILED (libFuzzer exit $rc), whole log: $log"
  exit 1
fi
