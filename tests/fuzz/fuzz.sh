#!/bin/sh
# fuzz.sh: build the libFuzzer harnesses (tests/fuzz/fuzz_*.c) with clang, ASan and UBSan, then
# run each for FUZZ_TIME seconds from its committed seed corpus; run by `make fuzz`.
# Environment (set by the Makefile): FUZZ_CC, FUZZ_CFLAGS (library include flags), FUZZ_LIBS,
# FUZZ_SOURCES (the library's sources, relative to top_srcdir), FUZZ_GENERATED (generated
# sources, relative to the build directory), top_srcdir, FUZZ_TIME, FUZZ_MAX_LEN, FUZZ_JOBS.
# Arguments: the harnesses to run (netlist expr units csv json). Everything it writes goes under
# tests/fuzz/out/ of the build directory: obj/ and bin/ (the build), work/HARNESS/ (inputs the
# run found interesting; the committed corpus is only read), findings/ (crash, leak and timeout
# inputs). Prints one "PASS:"/"FAIL:" line per harness and an automake-style summary
# ("# PASS: N", "# FAIL: N"); exits 1 when a harness failed to build or found something.
: "${FUZZ_CC:?}" "${top_srcdir:?}" "${FUZZ_SOURCES:?}"
time=${FUZZ_TIME:-20}
max_len=${FUZZ_MAX_LEN:-1048576}
jobs=${FUZZ_JOBS:-2}
out=tests/fuzz/out
san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cflags="-std=c11 -D_GNU_SOURCE -pthread -g -O1 $san -I. -I$top_srcdir/src/bd -I$top_srcdir/blocks \
-I$top_srcdir/src/engine -I$top_srcdir/src/proc -I$top_srcdir/src/plot ${FUZZ_CFLAGS:-}"
mkdir -p "$out/obj" "$out/bin" "$out/findings" || exit 99

# ---- build: the library once (instrumented for coverage), then one program per harness ----
# An object is rebuilt when its source or any header of the tree is newer.
newest_h=$(ls -t $(find "$top_srcdir/src" "$top_srcdir/blocks" -name '*.h') | head -n 1)
list=$out/obj/sources
: >"$list"
for s in $FUZZ_SOURCES $FUZZ_GENERATED; do
  case $s in *.c) ;; *) continue ;; esac
  src=$top_srcdir/$s
  [ -f "$src" ] || src=$s # a generated source, in the build directory
  o=$out/obj/$(printf '%s' "${s%.c}" | tr '/' '_').o
  if [ ! -f "$o" ] || [ "$src" -nt "$o" ] || [ "$newest_h" -nt "$o" ]; then
    printf '%s %s\n' "$src" "$o" >>"$list"
  fi
done
if [ -s "$list" ]; then
  echo "fuzz: compiling $(wc -l <"$list") library sources with $FUZZ_CC"
  # shellcheck disable=SC2086
  xargs -P "$jobs" -L 1 sh -c '$0 '"$cflags"' -fsanitize=fuzzer-no-link -c "$1" -o "$2" || exit 255' \
    "$FUZZ_CC" <"$list" || { echo "fuzz: the library did not compile"; exit 1; }
fi
passed=0
failed=0
for h in "$@"; do
  bin=$out/bin/fuzz_$h
  # shellcheck disable=SC2086
  if ! $FUZZ_CC $cflags -fsanitize=fuzzer "$top_srcdir/tests/fuzz/fuzz_$h.c" $out/obj/*.o \
      ${FUZZ_LIBS:-} -lm -o "$bin"; then
    echo "FAIL: fuzz_$h: does not build"
    failed=$((failed + 1))
  fi
done
[ $failed -eq 0 ] || { printf '# PASS: %d\n# FAIL: %d\n' 0 "$failed"; exit 1; }

# ---- run ----
for h in "$@"; do
  work=$out/work/$h
  log=$out/fuzz_$h.log
  mkdir -p "$work"
  rm -f "$out/findings/$h-"*
  # the netlist seeds from diagrams/vehicles find their subsystems and data from there
  FUZZ_NETLIST_PATH=$top_srcdir/diagrams/vehicles/camry_2018.xml \
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:allocator_may_return_null=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS=suppressions=$top_srcdir/tests/lsan.supp:print_suppressions=0 \
    "$out/bin/fuzz_$h" -max_total_time="$time" -max_len="$max_len" -timeout=10 \
      -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$out/findings/$h-" \
      "$work" "$top_srcdir/tests/fuzz/corpus/$h" >"$log" 2>&1
  rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  found=$(ls "$out/findings/$h-"* 2>/dev/null | head -n 1)
  if [ $rc -eq 0 ] && [ -z "$found" ]; then
    echo "PASS: fuzz_$h: ${runs:-?} inputs in ${time} s, nothing found"
    passed=$((passed + 1))
  else
    echo "FAIL: fuzz_$h: exit $rc; input: ${found:-(none written)}; log: $log"
    grep -m 1 -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error|==ERROR|Timeout' "$log"
    grep -m 8 -E '^ *#[0-9]+ ' "$log"
    failed=$((failed + 1))
  fi
done
printf '# PASS: %d\n# FAIL: %d\n' "$passed" "$failed"
[ $failed -eq 0 ]
