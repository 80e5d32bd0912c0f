#!/bin/sh
# Issue 16's benchmark, ours beside Octave's n4sid on the same data, in one run (not part of CI):
# N4SID on 100,000 samples of 4 inputs and 2 outputs at order 9 (then our PEM refinement), one core each
# (taskset, OPENBLAS_NUM_THREADS=1), times and peak resident memory (/usr/bin/time -v) of both.
#   scripts/oracles/ident_bench_vs_octave.sh [BUILD_DIR] [REPEATS]
# BUILD_DIR (default build/release) must hold tests/bench/bench_ident (-DAMBSTUDIO_BENCHMARKS=ON, Release).
# Needs octave-cli with octave-control (Debian 12: apt-get install octave octave-control).
# Our times are Google Benchmark's CPU time per N4SID call; Octave's the CPU time of its n4sid call
# (cputime); the peak RSS is each whole process's (Octave's includes its interpreter: the baseline line).
set -eu
build=${1:-build/release}
repeats=${2:-3}
bench=$build/tests/bench/bench_ident
here=$(dirname "$0")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cpu=$(taskset -pc $$ | sed 's/.*: //; s/[,-].*//')  # the first core this shell may use
one_core="taskset -c $cpu"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1

peak() { sed -n 's/.*Maximum resident set size (kbytes): //p' "$1" | awk '{ printf "%.0f MB", $1 / 1024 }'; }

"$bench" --write-data="$work/data.csv"
echo "data: $(wc -l < "$work/data.csv") lines (header + 100,000 samples), $(du -h "$work/data.csv" | cut -f1), generated once"
echo "machine: $(getconf _NPROCESSORS_ONLN) cores online, load $(cut -d' ' -f1-3 /proc/loadavg); each run pinned to core $cpu"
for k in $(seq "$repeats"); do
  echo "--- run $k"
  /usr/bin/time -v -o "$work/ours.time" $one_core "$bench" --data="$work/data.csv" --benchmark_format=console \
      --benchmark_counters_tabular=false 2>/dev/null |
    awk '/^N4sid|^PemAfter/ { printf "ours %-48s %8.0f ms CPU (%s ms wall)\n", $1, $4, $2 }
         /^PemAfter/ { printf "    "; for (i = 7; i <= NF; ++i) printf " %s", $i; print "" }'
  echo "ours peak RSS (data, N4SID and PEM): $(peak "$work/ours.time")"
  for variant in "default" "10" "10 qr"; do
    # shellcheck disable=SC2086  # the variant is two words when it names the algorithm
    /usr/bin/time -v -o "$work/octave.time" $one_core octave-cli "$here/ident_bench_octave.m" "$work/data.csv" $variant \
        2>/dev/null | grep '^octave n4sid'
    echo "   peak RSS $(peak "$work/octave.time")"
  done
done
/usr/bin/time -v -o "$work/baseline.time" octave-cli "$here/ident_bench_octave.m" "$work/data.csv" baseline > /dev/null 2>&1
echo "octave baseline (interpreter, control package and the data loaded, no n4sid): peak RSS $(peak "$work/baseline.time")"
