#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (AddressSanitizer + UndefinedBehaviorSanitizer) in
# build/fuzz and runs each: by default for 10^6 executions, with --smoke for a few seconds each (CI). Each
# run starts from a copy of tests/fuzz/corpus/<target> (the checked-in corpus is not grown by a run) and
# leaves crash-*, oom-* and timeout-* inputs in build/fuzz/findings/<target>/. Prints one line per target:
# executions, seconds, findings. Exits non-zero if any target found something.
#   scripts/fuzz.sh [--smoke] [target ...]     (targets: csv model system set request excitation_spec excitation_json)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1

limit=(-runs=1000000)
if [ "${1:-}" = "--smoke" ]; then
  limit=(-max_total_time=3)
  shift
fi
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(csv model system set request excitation_spec excitation_json)

# libFuzzer is in libclang-rt-14-dev, which clang only recommends (and scripts/install-deps.sh does not
# install: CI does not fuzz).
if ! command -v clang++ >/dev/null || [ ! -f "$(clang++ -print-file-name=libclang_rt.fuzzer-x86_64.a)" ]; then
  echo "fuzz.sh: needs clang and libFuzzer: apt-get install clang libclang-rt-14-dev" >&2
  exit 2
fi
CC=clang CXX=clang++ cmake -S . -B build/fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAMBSTUDIO_FUZZ=ON >/dev/null
cmake --build build/fuzz -j2 --target "${targets[@]/#/fuzz_}" >/dev/null

# Inputs of up to 4 KiB hold any realistic spec, request or override and the seeds' model and system
# files; a timeout of 10 s per input is far above any parse (hangs still show).
options=(-max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=0
for t in "${targets[@]}"; do
  work=build/fuzz/findings/$t
  rm -rf "$work" && mkdir -p "$work/corpus"
  cp tests/fuzz/corpus/"$t"/* "$work/corpus/"
  log=$work/log.txt
  start=$(date +%s)
  # Inside $work: a file the input names by a relative path ("base", "controller") is looked up there.
  status=0
  (cd "$work" && "$root/build/fuzz/tests/fuzz/fuzz_$t" "${options[@]}" "${limit[@]}" -artifact_prefix=./ corpus \
    </dev/null >log.txt 2>&1) || status=$?
  seconds=$(($(date +%s) - start))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  findings=$(find "$work" -maxdepth 1 -name 'crash-*' -o -maxdepth 1 -name 'oom-*' -o -maxdepth 1 -name 'timeout-*' \
    -o -maxdepth 1 -name 'leak-*' | wc -l)
  printf 'fuzz_%-16s %9s executions %5ss %s findings\n' "$t" "${runs:-?}" "$seconds" "$findings"
  if [ "$status" -ne 0 ] || [ "$findings" -ne 0 ]; then
    failed=1
    grep -m1 -E 'ERROR|FUZZ FINDING|runtime error|terminate' "$log" | sed 's/^/  /' || true
    echo "  log: $log"
  fi
done
exit $failed
