#!/usr/bin/env bash
# Runs every libFuzzer harness of tests/fuzz for a bounded time (FUZZ_SECONDS each, default 25)
# from a copy of its seed corpus (tests/fuzz/corpus/<name>/; the checked-in corpus is not changed),
# with a memory limit per input and a time limit per input; prints the executions each reached.
# A crash, a leak, a timeout or an out-of-memory fails the script and leaves the input in
# $FUZZ_OUT/<name>/ (default: a temporary directory, printed).
#   scripts/fuzz.sh [build-dir]     (a build with -DMOPS_BUILD_FUZZERS=ON, default build-asan)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build-asan}"
seconds="${FUZZ_SECONDS:-25}"
out="${FUZZ_OUT:-$(mktemp -d)}"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
status=0
for name in protocol config transcript openai; do
  bin="$build/fuzz/mops_fuzz_$name"
  [ -x "$bin" ] || { echo "fuzz: $bin is missing (configure with -DMOPS_BUILD_FUZZERS=ON)" >&2; exit 2; }
  mkdir -p "$out/$name/corpus" "$out/$name/artifacts"
  cp "$root/tests/fuzz/corpus/$name/"* "$out/$name/corpus/"
  log="$out/$name/log.txt"
  if "$bin" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
       -artifact_prefix="$out/$name/artifacts/" "$out/$name/corpus" >"$log" 2>&1; then
    runs="$(grep -oE 'Done [0-9]+ runs' "$log" | tail -1 | grep -oE '[0-9]+' || echo '?')"
    echo "fuzz: $name: $runs executions in ${seconds} s, no crash, leak, hang or memory blow-up"
  else
    echo "fuzz: $name FAILED; its log and input: $out/$name" >&2
    tail -40 "$log" >&2
    status=1
  fi
done
exit $status
