#!/usr/bin/env bash
# runFuzzers.sh CONFIG [--build-only] [TARGET...]
#   Builds the libFuzzer targets with clang++ (Fuzzers.mk), writes their seed corpora, replays
#   every input kept in test/fuzz/regressions/<target>/, then fuzzes each target for
#   $PCISPH_FUZZ_SECONDS seconds (default 60). A finding is a crash, a sanitizer report, an
#   exception other than pcisph::InputError, an input slower than 10 s or over 2048 MB.
#   CONFIG (written by test/fuzz/CMakeLists.txt) sets CLANGXX, SOURCE_DIR, FUZZ_DIR,
#   VTK_INCLUDES and VTK_LIBS.
#   Exit status: 0 no finding, 1 a finding or a failed build, 77 no clang with libFuzzer (or
#   no make) here.
#   Environment: PCISPH_FUZZ_SECONDS (per target), PCISPH_FUZZ_JOBS (build jobs, default 2),
#   PCISPH_FUZZ_RSS_MB (default 2048), PCISPH_FUZZ_ROUNDTRIP=1 (toString must parse again).
set -u
config=${1:?usage: runFuzzers.sh CONFIG [--build-only] [TARGET...]}
shift
# shellcheck source=/dev/null
source "$config"

buildOnly=0
if [ "${1:-}" = "--build-only" ]; then buildOnly=1; shift; fi
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(fuzzDictionary fuzzDictionaryInclude fuzzParticleFile fuzzParticleSeries)
seconds=${PCISPH_FUZZ_SECONDS:-60}
rssMb=${PCISPH_FUZZ_RSS_MB:-2048}
here="$SOURCE_DIR/test/fuzz"

if [ -z "${CLANGXX:-}" ] || ! command -v "$CLANGXX" > /dev/null 2>&1; then
    echo "runFuzzers: clang++ not found; the fuzz targets are skipped"
    exit 77
fi
if ! command -v make > /dev/null 2>&1; then
    echo "runFuzzers: make not found; the fuzz targets are skipped"
    exit 77
fi
mkdir -p "$FUZZ_DIR/tmp" "$FUZZ_DIR/artifacts"
probe="$FUZZ_DIR/tmp/probe.cpp"
printf '%s\n' '#include <cstddef>' '#include <cstdint>' \
    'extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }' > "$probe"
if ! "$CLANGXX" -fsanitize=fuzzer,address,undefined "$probe" -o "$FUZZ_DIR/tmp/probe" > /dev/null 2>&1; then
    echo "runFuzzers: $CLANGXX cannot build libFuzzer targets (libclang-rt-dev missing?); skipped"
    exit 77
fi

echo "runFuzzers: building with $CLANGXX in $FUZZ_DIR"
if ! make --no-print-directory -f "$here/Fuzzers.mk" -j"${PCISPH_FUZZ_JOBS:-2}" SRC="$SOURCE_DIR" \
        OUT="$FUZZ_DIR" CXX="$CLANGXX" VTK_INCLUDES="$VTK_INCLUDES" VTK_LIBS="$VTK_LIBS"; then
    echo "runFuzzers: the fuzz targets do not build"
    exit 1
fi
[ $buildOnly -eq 1 ] && exit 0

export TMPDIR="$FUZZ_DIR/tmp"
# A small quarantine: most of the parser's time under ASan went to fresh pages otherwise.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:quarantine_size_mb=32}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$here/lsan.supp:print_suppressions=0}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

# ---- seed corpora ------------------------------------------------------------------------
seedDict="$FUZZ_DIR/seeds/dictionary"
seedVtu="$FUZZ_DIR/seeds/particleFile"
rm -rf "$seedDict" "$seedVtu"
mkdir -p "$seedDict" "$seedVtu"
cp "$here"/corpus/dictionary/* "$seedDict"/
# The tutorials' and etc/'s current dictionaries, whatever they are today.
for f in "$SOURCE_DIR"/tutorials/*/system/* "$SOURCE_DIR"/tutorials/*/constant/* \
         "$SOURCE_DIR"/etc/caseDicts/*; do
    [ -f "$f" ] || continue
    [ "$(stat -c %s "$f")" -le 65536 ] || continue
    rel=${f#"$SOURCE_DIR"/}
    cp "$f" "$seedDict/${rel//\//_}"
done
if ! "$FUZZ_DIR/writeVtuSeeds" "$seedVtu"; then
    echo "runFuzzers: writeVtuSeeds failed"
    exit 1
fi

seedsOf() {
    case $1 in
    fuzzParticleFile) echo "$seedVtu" ;;
    fuzzParticleSeries) echo "$here/corpus/series" ;;
    *) echo "$seedDict" ;;
    esac
}
dictOf() {
    case $1 in
    fuzzParticleFile) echo "$here/vtu.dict" ;;
    fuzzParticleSeries) echo "$here/json.dict" ;;
    *) echo "$here/dictionary.dict" ;;
    esac
}
limits=(-timeout=10 -rss_limit_mb="$rssMb" -malloc_limit_mb="$rssMb")

status=0
summary=()
for t in "${targets[@]}"; do
    bin="$FUZZ_DIR/$t"
    log="$FUZZ_DIR/$t.log"
    : > "$log"
    # ---- replay the kept reproducers, one by one ---------------------------------------
    failedReplays=0
    if [ -d "$here/regressions/$t" ]; then
        for f in "$here/regressions/$t"/*; do
            [ -f "$f" ] || continue
            if ! "$bin" "${limits[@]}" "$f" > "$FUZZ_DIR/replay.log" 2>&1; then
                failedReplays=$((failedReplays + 1))
                echo "=== $t: regression input FAILS: ${f#"$SOURCE_DIR"/}"
                # The report's first line and the innermost frames.
                grep -E 'ERROR|terminate|what\(\)|inconsistent|InputError|#[0-4] 0x' "$FUZZ_DIR/replay.log" |
                    sed 's/ (BuildId: [0-9a-f]*)//' | head -6
            fi
        done
    fi
    # ---- fuzz for a bounded time -------------------------------------------------------
    mkdir -p "$FUZZ_DIR/corpus/$t"
    echo "=== $t: fuzzing for $seconds s (log: $log)"
    "$bin" "${limits[@]}" -max_total_time="$seconds" -max_len=16384 -dict="$(dictOf "$t")" \
        -close_fd_mask=3 -print_final_stats=1 -artifact_prefix="$FUZZ_DIR/artifacts/$t-" \
        "$FUZZ_DIR/corpus/$t" "$(seedsOf "$t")" >> "$log" 2>&1
    rc=$?
    done=$(grep -E '^Done [0-9]+ runs in [0-9]+ second' "$log" | tail -1)
    runs=$(grep -E '^stat::number_of_executed_units:' "$log" | tail -1 | awk '{print $2}')
    if [ $rc -ne 0 ]; then
        status=1
        echo "=== $t: FINDING (libFuzzer exit $rc); the end of its log:"
        tail -n 60 "$log"
        ls -1 "$FUZZ_DIR/artifacts/" | grep "^$t-" | sed 's/^/    artifact: /'
        summary+=("$t: FINDING after ${runs:-?} runs; ${failedReplays} regression input(s) failing")
    else
        echo "$done"
        summary+=("$t: ${done:-no stats line}; ${failedReplays} regression input(s) failing")
    fi
    [ $failedReplays -gt 0 ] && status=1
done

echo "=== summary (PCISPH_FUZZ_SECONDS=$seconds)"
printf '  %s\n' "${summary[@]}"
exit $status
