#!/usr/bin/env bash
# Bounded libFuzzer campaign over every mesh reader (MSH, medit, sol).
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET]      (default 60)
#
# Builds tests/fuzz/fuzz_{msh,medit,sol} with clang++ and
# -fsanitize=fuzzer,address,undefined (the library with fuzzer-no-link) in
# $LAMINA_FUZZ_BUILD_DIR (default: <repo>/build-fuzz), writes seed corpora
# with fuzz_seeds (inputs made by our writers), then runs each target for the
# given time. Exits non-zero if any target finds a crash, leak, timeout or
# out-of-memory input, printing the reproducer paths. Found inputs belong in
# tests/fuzz/regressions/<msh|medit|sol>/ (the mutation test replays them).
# PETSc/MPI are found at configure time but not linked by the fuzzers.
set -euo pipefail

secs=${1:-60}
case "$secs" in '' | *[!0-9]*) echo "fuzz.sh: seconds must be a positive integer, got '$secs'" >&2; exit 2 ;; esac
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${LAMINA_FUZZ_BUILD_DIR:-$repo/build-fuzz}
jobs=${LAMINA_FUZZ_JOBS:-2}

for tool in clang clang++ cmake; do
  command -v "$tool" >/dev/null || { echo "fuzz.sh: $tool not found (apt-get install clang libclang-rt-14-dev cmake)" >&2; exit 2; }
done

sanitize="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_CXX_FLAGS="$sanitize" -DCMAKE_C_FLAGS="$sanitize" -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g" \
  -DLAMINA_FUZZ=ON -DLAMINA_BUILD_TESTS=ON -DLAMINA_BUILD_BENCHMARKS=OFF >"$build.configure.log" 2>&1 ||
  { cat "$build.configure.log" >&2; exit 1; }
cmake --build "$build" --target fuzz_msh fuzz_medit fuzz_sol fuzz_seeds -j"$jobs" >"$build.build.log" 2>&1 ||
  { tail -50 "$build.build.log" >&2; exit 1; }

out=$build/fuzz
rm -rf "$out/seeds"
"$out/fuzz_seeds" "$out/seeds"

status=0
for target in msh medit sol; do
  dict=$repo/tests/fuzz/medit.dict
  [ "$target" = msh ] && dict=$repo/tests/fuzz/msh.dict
  corpus=$out/corpus/$target
  artifacts=$out/artifacts/$target
  rm -rf "$artifacts"
  mkdir -p "$corpus" "$artifacts"
  log=$out/fuzz_$target.log
  echo "== fuzz_$target: ${secs}s (log: $log)"
  rc=0
  "$out/fuzz_$target" "$corpus" "$out/seeds/$target" -dict="$dict" \
    -max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 -max_len=16384 \
    -artifact_prefix="$artifacts/" -print_final_stats=1 >"$log" 2>&1 || rc=$?
  grep -E '^(stat::number_of_executed_units|stat::peak_rss_mb)' "$log" || true
  found=$(find "$artifacts" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | sort)
  if [ "$rc" -ne 0 ] || [ -n "$found" ]; then
    status=1
    echo "!! fuzz_$target failed (exit $rc); last lines of the log:" >&2
    grep -E 'ERROR|lamina fuzz|SUMMARY|==[0-9]+==' "$log" | head -20 >&2 || tail -20 "$log" >&2
    for f in $found; do
      echo "!! reproducer: $f" >&2
      echo "   replay:     $out/fuzz_$target $f" >&2
      echo "   keep it:    cp $f $repo/tests/fuzz/regressions/$target/" >&2
    done
  fi
done
[ "$status" -eq 0 ] && echo "fuzz.sh: no crash found (${secs}s per target)"
exit "$status"
