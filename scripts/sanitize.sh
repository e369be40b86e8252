#!/usr/bin/env bash
# The sanitizer job, under AddressSanitizer and UndefinedBehaviorSanitizer (clang, preset asan,
# build-asan/; harness/cli/CMakeLists.txt names the libraries compiled with the checks):
#   1. the unit tests of the mesh readers, mesh validation and the simulator step;
#   2. the command-line tests labelled sanitized-cli (ctest), on the sanitizer build's atlas-bench:
#      evaluate over CGAL's meshes and the hostile files, the commands' checks, durable writes, a
#      whole `run`;
#   3. one libFuzzer target per format (OBJ, OFF, PLY, STL, glTF, GLB: our checks and readers, then
#      Assimp) for a fixed number of runs from a fixed seed, seeded with the test packages' files
#      and the hostile files of tests/harness/cli/hostile_cases.py.
# A failing test fails the job (a sanitizer report exits 86, which no test expects); a fuzz finding
# is printed as a FINDING line and kept in build-asan/fuzz/findings-* (see below). Prints each
# target's runs and time.
#
#   ATLAS_FUZZ_RUNS     inputs per target (default: OBJ 20000, OFF 5000, PLY 10000, STL 1500, glTF
#                       20000, GLB 20000, about 10 to 30 s each here: Assimp reads OFF and STL slowest)
#   ATLAS_FUZZ_FORMATS  which targets, started in this order, one per core at a time (default:
#                       stl obj off ply gltf glb, the slowest first)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
formats="${ATLAS_FUZZ_FORMATS:-stl obj off ply gltf glb}"
cache="${ATLAS_BENCH_CACHE:-$HOME/.cache/atlas-bench}"

# atlas-bench here links the release build's archives of the libraries above the simulator
# (ATLAS_PLAIN_LAYERS_FROM); they are brought up to date first (a no-op after scripts/build.sh).
cmake --preset release >/dev/null
cmake --build build --target atlas_ingest atlas_run atlas_reports atlas_judging -- -j"$(nproc)" >/dev/null
cmake --preset asan >/dev/null
targets=(atlas_sanitized_tests atlas-bench atlas_fuzz_obj atlas_fuzz_off atlas_fuzz_ply atlas_fuzz_stl atlas_fuzz_gltf
         atlas_fuzz_glb)
cmake --build build-asan --target "${targets[@]}" -- -j"$(nproc)"

# Leaks inside Assimp (a Debian library, kept in its static state) are suppressed; ours are findings.
# A report exits 86: the command-line tests expect 0, 1 or 2, so none can mistake one for a verdict.
export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp"
export UBSAN_OPTIONS=print_stacktrace=1:exitcode=86
ASAN_OPTIONS=detect_leaks=1:exitcode=86 ./build-asan/tests/atlas_sanitized_tests --gtest_brief=1
ASAN_OPTIONS=detect_leaks=1:exitcode=86 ctest --test-dir build-asan -L sanitized-cli -j"$(nproc)" --output-on-failure

# One fuzz target: seeds, a fixed number of runs, and its report lines in build-asan/fuzz/<format>.report.
fuzz() {
  local format=$1 default runs corpus start
  case "$format" in obj | gltf | glb) default=20000 ;; off) default=5000 ;; ply) default=10000 ;; *) default=1500 ;; esac
  runs="${ATLAS_FUZZ_RUNS:-$default}"
  corpus="build-asan/fuzz/corpus-$format"
  rm -rf "$corpus" && mkdir -p "$corpus"
  # Seeds: the test packages' files of this format, up to 64 kB each, and the hostile test files.
  { dpkg -L assimp-testmodels 2>/dev/null; ls -d "$cache"/cgal/data/meshes/* 2>/dev/null; } |
    grep -i "\.$format\$" | while read -r f; do
      [ -f "$f" ] && [ "$(stat -c %s "$f")" -le 65536 ] && cp "$f" "$corpus/" || true
    done
  python3 tests/harness/cli/hostile_cases.py --seeds "$corpus" ".$format" > /dev/null
  start=$SECONDS
  {
    ASAN_OPTIONS=detect_leaks=1 "./build-asan/tests/atlas_fuzz_$format" \
      -seed=1 -runs="$runs" -max_len=65536 -rss_limit_mb=2048 -timeout=25 \
      -artifact_prefix="build-asan/fuzz/findings-$format-" "$corpus" > "build-asan/fuzz/$format.log" 2>&1 || {
        # Reported, not fatal: most findings so far are Assimp's own faults, and a fuzzer's path moves
        # with every change, so a new one must not turn an unrelated commit red. Each finding becomes a
        # test under tests/ (and a check before Assimp) in the session that reads this line.
        # (|| true: a report without these words, e.g. ASan's own "CHECK failed", must not end the script)
        grep -E "ERROR|SUMMARY|ai_assert|CHECK failed" "build-asan/fuzz/$format.log" | head -n 5 || true
        echo "sanitize: FINDING: the $format fuzz target found a failing input: $(ls build-asan/fuzz/findings-$format-* 2>/dev/null | head -n 1)"
      }
    echo "sanitize: fuzz $format: $(grep -o 'Done [0-9]* runs in [0-9]* second(s)' "build-asan/fuzz/$format.log"), $(ls "$corpus" | wc -l) corpus files after, $((SECONDS - start)) s"
  } > "build-asan/fuzz/$format.report"
}

# The targets run side by side, one per core (each is one process with a fixed seed and run count,
# so running them together changes none of their paths); the reports print in format order.
mkdir -p build-asan/fuzz
rm -f build-asan/fuzz/*.report  # an earlier run's report must not stand in for a target that did not finish
lanes=$(nproc)
for format in $formats; do
  while [ "$(jobs -rp | wc -l)" -ge "$lanes" ]; do wait -n || true; done
  fuzz "$format" &
done
wait
for format in $formats; do
  cat "build-asan/fuzz/$format.report" 2>/dev/null || true
  grep -q "^sanitize: fuzz $format:" "build-asan/fuzz/$format.report" 2>/dev/null ||
    { echo "sanitize: the $format fuzz target did not finish"; exit 1; }
done
