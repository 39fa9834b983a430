#!/usr/bin/env bash
# Runs fuzz targets (default: all): each reader for RUNS executions
# (default 10^6) or SECONDS (default 1800), whichever comes first, the
# renderer for SECONDS. Seeds come from the examples and tests; new inputs
# go to fuzz/corpus/TARGET, crashes to fuzz/artifacts/TARGET. Prints each
# target's execution count and time.
#   ./run.sh                 every target
#   ./run.sh obj texture     just these
set -uo pipefail
cd "$(dirname "$0")"
runs=${RUNS:-1000000}
seconds=${SECONDS_LIMIT:-1800}
targets=${*:-scene model_file txi obj png_indexed texture render}
root=..
seed() { # target, files...
    local t=$1; shift
    mkdir -p "corpus/$t"
    for f in "$@"; do [ -f "$f" ] && cp -n "$f" "corpus/$t/" ; done
}
seed scene $root/examples/scenes/*.toml $root/examples/quality/*.toml
seed model_file $root/examples/models/*.txm
seed obj $root/examples/models/*.obj
seed txi $(find $root/crates -name '*.txi' -size -64k 2>/dev/null)
seed png_indexed $(find $root/crates -name '*.png' -size -16k 2>/dev/null | head -20)
mkdir -p corpus/texture
for f in $(find $root/crates -name '*.png' -size -16k 2>/dev/null | head -20); do
    { printf '\0'; cat "$f"; } > "corpus/texture/png_$(basename "$f")"
done
for f in $(find $root/crates -name '*.exr' -size -64k 2>/dev/null | head -5); do
    { printf '\1'; cat "$f"; } > "corpus/texture/exr_$(basename "$f")"
done
run() { # target, libFuzzer flags...
    mkdir -p "corpus/$1"
    local t=$1; shift
    echo "== $t"
    cargo +nightly fuzz run -O "$t" "corpus/$t" -- -timeout=20 -rss_limit_mb=4096 \
        -print_final_stats=1 "$@" 2>&1 \
        | grep -E "^Done|stat::number_executed_units|SUMMARY|panicked|ERROR|Test unit written" | tail -6
}
for t in $targets; do
    if [ "$t" = render ]; then
        run render -max_total_time="$seconds"
    else
        run "$t" -runs="$runs" -max_total_time="$seconds"
    fi
done
