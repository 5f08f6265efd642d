#!/usr/bin/env bash
# Fuzzes every target of a fuzz build: run_fuzzers.sh BUILD_DIR SECONDS [TARGET...] (default: all),
# two at a time (JOBS), each for SECONDS from its committed corpus plus what earlier runs in
# BUILD_DIR found (BUILD_DIR/fuzz-corpus/NAME; the committed corpus is never written). Prints one
# line per target: executions, exec/s and edge coverage (libFuzzer's cov:), the figures of
# README.md. Fails when a target fails: the log is BUILD_DIR/fuzz-logs/NAME.log, the input
# BUILD_DIR/findings/NAME-crash-… (or leak-, timeout-, oom-).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "$1" && pwd)
seconds=$2
shift 2
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$build"/tests/fuzz/*_fuzzer; do targets+=("$(basename "${f%_fuzzer}")"); done
fi
mkdir -p "$build/fuzz-logs" "$build/findings"

# Stack traces for UBSan reports too; ASan and UBSan stop at the first report (libFuzzer saves the input).
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

fuzz_one() {  # fuzz_one NAME: exit status of the fuzzer
  local name=$1 work="$build/fuzz-corpus/$1"
  mkdir -p "$work"
  "$build/tests/fuzz/${name}_fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$build/findings/$name-" "$work" "$here/corpus/$name" \
    >"$build/fuzz-logs/$name.log" 2>&1
}

summary() {  # summary NAME STATUS: one line from the log's final statistics
  local log="$build/fuzz-logs/$1.log"
  local runs rate cov
  runs=$(awk '/stat::number_of_executed_units/ { print $2 }' "$log")
  rate=$(awk '/stat::average_exec_per_sec/ { print $2 }' "$log")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | cut -d' ' -f2)
  printf '%-18s %s  execs %s  exec/s %s  cov %s\n' "$1" "$2" "${runs:-?}" "${rate:-?}" "${cov:-?}"
}

failed=0
pids=() names=()
wait_first() {
  local status=0
  wait "${pids[0]}" || status=$?
  if [ $status -eq 0 ]; then summary "${names[0]}" ok; else summary "${names[0]}" FAILED; failed=1; fi
  pids=("${pids[@]:1}") names=("${names[@]:1}")
}
for name in "${targets[@]}"; do
  fuzz_one "$name" &
  pids+=($!) names+=("$name")
  [ ${#pids[@]} -lt "${JOBS:-2}" ] || wait_first
done
while [ ${#pids[@]} -gt 0 ]; do wait_first; done
if [ $failed -ne 0 ]; then
  echo "run_fuzzers: a target failed; see $build/fuzz-logs/ and $build/findings/" >&2
fi
exit $failed
