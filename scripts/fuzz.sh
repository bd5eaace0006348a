#!/usr/bin/env bash
# The libFuzzer targets of tests/fuzz (one per reader: world, experiment, trial_line, npy), built
# with clang + ASan + UBSan into build-fuzz; replays the seed corpora, then fuzzes each reader for
# FUZZ_SECONDS (default 30) with a per-input timeout and a memory limit. Any crash, sanitizer
# report, leak, hang (-timeout) or blow-up (-rss_limit_mb) fails; the input is left under
# build-fuzz/artifacts/. Skipped (exit 0, with a message) where clang cannot link -fsanitize=fuzzer.
# FUZZ_TARGETS limits the readers, e.g. FUZZ_TARGETS="world npy".
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${FUZZ_SECONDS:-30}
READERS=${FUZZ_TARGETS:-world experiment trial_line npy}
probe=$(mktemp -d)
trap 'rm -rf "$probe"' EXIT
echo 'extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }' \
  >"$probe/p.cpp"
if ! command -v clang++ >/dev/null 2>&1 ||
   ! clang++ -fsanitize=fuzzer "$probe/p.cpp" -o "$probe/p" >/dev/null 2>&1; then
  echo "fuzz: skipped (clang++ with -fsanitize=fuzzer not available; scripts/setup.sh installs clang)"
  exit 0
fi
targets=""
for r in $READERS; do targets+=" fuzz_$r"; done
# Coverage instrumentation for the libraries too (fuzzer-no-link); warnings are gcc's job in the
# other builds (clang's set differs), so no -Werror here.
BUILD_DIR=build-fuzz TARGETS="${targets# }" bash scripts/build.sh \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRMPBENCH_SANITIZE=ON -DRMPBENCH_WERROR=OFF -DRMPBENCH_CUDA=OFF -DRMPBENCH_BENCHMARKS=OFF \
  -DRMPBENCH_RENDER=OFF -DRMPBENCH_TEST_DIRS=fuzz "-DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link"
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The seed corpora replayed once (also what ctest runs in build-fuzz).
ctest --test-dir build-fuzz --output-on-failure -R "^fuzz_($(echo $READERS | tr ' ' '|'))_corpus\$" \
  --timeout 300
artifacts=build-fuzz/artifacts
mkdir -p "$artifacts"
status=0
for r in $READERS; do
  bin=build-fuzz/tests/fuzz/fuzz_$r
  seeds=tests/fuzz/corpus/$r
  work=$(mktemp -d)  # new inputs go here; the committed seeds stay as they are
  dict=()
  [ "$r" != npy ] && dict=(-dict=tests/fuzz/json.dict)
  echo "fuzz: $r for ${SECONDS_EACH} s"
  if ! "$bin" "$work" "$seeds" "${dict[@]}" -max_total_time="$SECONDS_EACH" -timeout=10 \
      -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$artifacts/$r-" \
      >"$artifacts/$r.log" 2>&1; then
    tail -n 40 "$artifacts/$r.log"
    echo "fuzz: $r FAILED (input: $(ls -t "$artifacts"/"$r"-* 2>/dev/null | head -n 1))"
    status=1
  else
    grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$artifacts/$r.log" |
      tr '\n' ' '
    echo
  fi
  rm -rf "$work"
done
exit $status
