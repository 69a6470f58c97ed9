#!/usr/bin/env bash
# Runs every fuzz target (or the ones named) for SECONDS each (default 60) on its corpus:
#
#   fuzz/run.sh [SECONDS] [TARGET...]
#
# Needs the nightly toolchain (`rustup toolchain install nightly`); installs cargo-fuzz from
# crates.io when it is missing. The corpus of a target, fuzz/corpus/TARGET (not in git), starts
# from the stored seeds (fuzz/seeds/TARGET) and the repository's real files of that format, and
# keeps what the runs add. Each input is limited to 10 s and 2 GiB (a hang or an unbounded
# allocation is a failure); crashing inputs go to fuzz/artifacts/TARGET/. The figures of each
# run (executions, time, coverage edges) are printed at the end and written to
# fuzz/logs/summary.tsv; the script fails when a target found a crash, a hang or a leak.
#
# Environment: FUZZ_TARGET_DIR (build folder, default ~/.cache/paleomech-fuzz-target),
# FUZZ_JOBS (libFuzzer -fork processes per target, default 1: no fork mode), FUZZ_LOG_DIR (where
# the logs and summary.tsv go, default fuzz/logs), FUZZ_SEED (libFuzzer seed, default 1, so a
# smoke run is reproducible; 0 lets libFuzzer pick one).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET="${1:-60}"
shift || true
ALL=(obj stl ply vtp index_file motion osim scene mjcf)
[ "$#" -gt 0 ] && TARGETS=("$@") || TARGETS=("${ALL[@]}")
export CARGO_TARGET_DIR="${FUZZ_TARGET_DIR:-$HOME/.cache/paleomech-fuzz-target}"
JOBS="${FUZZ_JOBS:-1}"

if ! cargo +nightly fuzz --version > /dev/null 2>&1; then
    cargo +nightly install cargo-fuzz --locked
fi

# Seeds: the stored ones plus the repository's files of each format (meshes up to 300 kB, so
# that an execution stays fast; -max_len below cuts larger ones).
seed() { # seed TARGET FILE...
    mkdir -p "fuzz/corpus/$1"
    local t="$1"
    shift
    for f in "$@"; do
        [ -f "$f" ] && [ "$(stat -c %s "$f")" -le 300000 ] && cp "$f" "fuzz/corpus/$t/$(echo "$f" | tr / _)"
    done
    return 0
}
for t in "${ALL[@]}"; do
    mkdir -p "fuzz/corpus/$t"
    [ -d "fuzz/seeds/$t" ] && cp fuzz/seeds/"$t"/* "fuzz/corpus/$t/"
done
seed obj $(git ls-files '*.obj')
seed vtp $(git ls-files '*.vtp')
seed osim $(git ls-files '*.osim')
seed motion $(git ls-files '*.mot' '*.sto')
seed scene $(git ls-files '*.rhai')
seed mjcf $(git ls-files '*.xml' | grep -v -e '^fuzz/' -e 'Cargo' || true)
# Index files: the repository's are plain text; the target reads a vertex count first.
for f in $(git ls-files '*.idx' '*.txt' | grep -i -e index -e select || true); do
    { printf '\xff\xff'; cat "$f"; } > "fuzz/corpus/index_file/$(echo "$f" | tr / _)"
done

build_start=$(date +%s)
cargo +nightly fuzz build -O
echo "fuzz targets built in $(( $(date +%s) - build_start )) s"

LOGS="${FUZZ_LOG_DIR:-fuzz/logs}"
mkdir -p "$LOGS"
printf 'target\tseconds\texecutions\texec_per_s\tedges\tfeatures\tcorpus\tresult\n' > "$LOGS/summary.tsv"
failed=0
for t in "${TARGETS[@]}"; do
    dict=()
    parallel=()
    [ "$JOBS" -gt 1 ] && parallel=(-fork="$JOBS")
    max_len=65536
    case "$t" in
        osim) dict=(-dict=fuzz/dict/osim.dict) max_len=131072 ;;
        scene) dict=(-dict=fuzz/dict/rhai.dict) ;;
        mjcf) dict=(-dict=fuzz/dict/mjcf.dict) max_len=131072 ;;
    esac
    mkdir -p "fuzz/artifacts/$t"
    log="$LOGS/$t.log"
    start=$(date +%s)
    result=ok
    if ! cargo +nightly fuzz run -O "$t" "fuzz/corpus/$t" -- \
        -max_total_time="$SECONDS_PER_TARGET" -seed="${FUZZ_SEED:-1}" -timeout=10 -rss_limit_mb=2048 \
        -malloc_limit_mb=2048 -max_len="$max_len" -print_final_stats=1 \
        -artifact_prefix="fuzz/artifacts/$t/" "${dict[@]}" "${parallel[@]}" > "$log" 2>&1; then
        result=FAILED
        failed=1
    fi
    elapsed=$(( $(date +%s) - start ))
    # -a: the log may hold NUL bytes (the target's own output of a fuzz input), which makes
    # grep call it binary and print no line; `|| true`: a missing figure is "?", not an exit.
    last=$(grep -a -h -E '^#[0-9]+' "$log" | tail -n 1 || true)
    execs=$(grep -a -h 'stat::number_of_executed_units' "$log" | awk '{s += $2} END {print s + 0}' || true)
    # Fork mode prints no final stats: the last status line counts the executions.
    [ "$execs" = 0 ] && execs=$(echo "$last" | grep -o -E '^#[0-9]+' | tr -d '#' || true)
    execs="${execs:-0}"
    edges=$(echo "$last" | grep -o 'cov: [0-9]*' | awk '{print $2}' || true)
    feats=$(echo "$last" | grep -o 'ft: [0-9]*' | awk '{print $2}' || true)
    corpus=$(echo "$last" | grep -o 'corp: [0-9]*' | awk '{print $2}' || true)
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$t" "$elapsed" "$execs" \
        "$(( execs / (elapsed > 0 ? elapsed : 1) ))" "${edges:-?}" "${feats:-?}" "${corpus:-?}" \
        "$result" >> "$LOGS/summary.tsv"
    if [ "$result" != ok ]; then
        grep -a -h -E 'panicked|ERROR: libFuzzer|SUMMARY|Test unit written' "$log" | head -n 8 >&2 || true
    fi
done
column -t -s $'\t' "$LOGS/summary.tsv"
exit "$failed"
