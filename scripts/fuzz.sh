#!/usr/bin/env bash
# Builds the libFuzzer targets (the fuzz preset: clang with AddressSanitizer and UndefinedBehaviorSanitizer) and
# runs each for a bounded time on its corpus in fuzz/corpus/<target>/.
#   scripts/fuzz.sh                 every target, 60 s each
#   scripts/fuzz.sh -t 300 pack     one target, 300 s
# A crash, a sanitizer report, a hang (an input over -timeout seconds) or an out-of-memory is a failure: the input
# is kept in build/fuzz/findings/<target>/ and the script exits 1. Put such an input into fuzz/corpus/<target>/
# as regression-<what>, fix the bug, and tests/fuzz/corpus_test.cpp replays it in every build from then on.
# New inputs that widen coverage go to build/fuzz/new/<target>/, not into the repository's corpus;
# `-merge=1` them in by hand when they are worth keeping. Needs scripts/setup.sh --fuzz (clang, compiler-rt).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds=60
targets=()
while (($#)); do
  case "$1" in
    -t) [[ $# -ge 2 && $2 =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: -t needs a number of seconds, got '${2:-}'" >&2; exit 2; }
        seconds=$2; shift 2 ;;
    scene|packing_csv|pack) targets+=("$1"); shift ;;
    *) echo "fuzz.sh: unknown argument '$1'; allowed: -t SECONDS, scene, packing_csv, pack" >&2; exit 2 ;;
  esac
done
((${#targets[@]})) || targets=(scene packing_csv pack)
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not found; run scripts/setup.sh --fuzz" >&2; exit 2; }

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target "${targets[@]/%/_fuzz}"

failed=0
for t in "${targets[@]}"; do
  new=build/fuzz/new/$t findings=build/fuzz/findings/$t
  mkdir -p "$new" "$findings"
  echo "fuzz.sh: $t for $seconds s"
  # -timeout: one input over 90 s is a hang (the slowest refusal, the packing's move budget of 5.8e6 moves for 24
  # spheres of 20 sites, takes about 40 s under the sanitizers); -rss_limit_mb: above 2 GB is a blow-up for 24 spheres.
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
      "build/fuzz/fuzz/${t}_fuzz" -max_total_time="$seconds" -timeout=90 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$findings/" "$new" "fuzz/corpus/$t" >"build/fuzz/$t.log" 2>&1; then
    failed=1
    echo "fuzz.sh: $t FAILED; the input is in $findings/, the log in build/fuzz/$t.log:" >&2
    grep -E "ERROR|SUMMARY|Finding|runtime error|timeout|out-of-memory|what\(\)" "build/fuzz/$t.log" | head -20 >&2
  else
    grep -E "stat::number_of_executed_units|cov:" "build/fuzz/$t.log" | tail -2
  fi
done
exit $failed
