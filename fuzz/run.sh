#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each (default 3: CI's short mode), seeded from the repo's
# own files and from outputs of the wipinch binary the tests already built (target/debug, built
# here if missing). Builds the targets with cargo itself, with the flags cargo-fuzz passes
# (rust-fuzz/cargo-fuzz src/project.rs: SanitizerCoverage's inline 8-bit counters, PC table,
# trace-compares and stack depth, `--cfg fuzzing`, debug assertions), so nothing needs
# installing: libFuzzer comes from the libfuzzer-sys crate. The short mode builds the `short`
# profile (opt-level 1: a cheap build for a few seconds a target); longer runs build `release`.
# Long mode, e.g. an hour a target:
#   fuzz/run.sh 3600
# With a nightly toolchain and cargo-fuzz, add AddressSanitizer: SANITIZER=address fuzz/run.sh 3600
# A crash leaves its input in fuzz/artifacts/<target>/ and fails the script: turn it into a
# regression test in the crate that owns the parser.
set -euo pipefail
cd "$(dirname "$0")"
SECONDS_EACH="${1:-3}"
SANITIZER="${SANITIZER:-none}"
triple="$(rustc -vV | sed -n 's/^host: //p')"
if [ "$SECONDS_EACH" -le 10 ]; then profile=short; else profile=release; fi

# Seeds: one valid input per parser.
seeds=corpus-seeds
rm -rf "$seeds" && mkdir -p "$seeds"
wipinch=../target/debug/wipinch
[ -x "$wipinch" ] || (cd .. && cargo build --locked --bin wipinch)
"$wipinch" scene --out "$seeds/scene" --with hole,fold,clutter --ply >/dev/null
"$wipinch" simulate --strip-length 10cm --segment-length 5mm --out "$seeds/run.json" >/dev/null
"$wipinch" sweep --strip-length 10cm --trials 2 --segment-length 5mm --out "$seeds/sweep.jsonl" >/dev/null
"$wipinch" plan --trials 0 --out "$seeds/plan.json" >/dev/null
seed() { mkdir -p "$seeds/$1" && cp "$2" "$seeds/$1/"; }
seed units <(printf '6cm')
seed fabric_toml ../crates/wipinch-mech/data/fabrics.toml
seed scenario_toml ../crates/wipinch-sim/scenarios/default.toml
seed camera_toml "$seeds/scene/camera.toml"
printf 'camera_height_m = 0.9\nmissing_blobs = 4\n[[holes]]\ncentre_m = [0.05, 0.0]\nradius_m = 0.02\n' > "$seeds/scene.toml"
seed scene_toml "$seeds/scene.toml"
seed recording ../crates/wipinch-mech/examples-data/wipe.csv
seed recording ../crates/wipinch-mech/examples-data/wipe.json
seed run_file "$seeds/run.json"
seed hand_toml ../crates/wipinch-hand/data/hand.toml
seed plan_json "$seeds/plan.json"
printf '{"frame": "world", "candidates": [{"point_m": [0.3, 0.0, 0.0], "yaw_rad": 0.5, "available_length_m": 0.2}]}' > "$seeds/detect.json"
seed plan_json "$seeds/detect.json"
seed depth_png "$seeds/scene/depth.png"
seed mask_png "$seeds/scene/mask.png"
seed ply "$seeds/scene/cloud.ply"
seed sweep_json <(sed -n '1s/^{"format":"wipinch-sweep","version":1,"spec"://;1s/}$//;1p;2,$p' "$seeds/sweep.jsonl")

if [ "$SANITIZER" != none ]; then
  command -v cargo-fuzz >/dev/null 2>&1 || cargo install cargo-fuzz --locked
  run_target() {
    cargo fuzz run --sanitizer "$SANITIZER" "$1" "corpus/$1" "$seeds/$1" -- "${@:2}"
  }
else
  RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares -Cllvm-args=-simplifycfg-branch-fold-threshold=0 \
-Cllvm-args=-sanitizer-coverage-stack-depth --cfg fuzzing -Cdebug-assertions ${RUSTFLAGS:-}" \
    cargo build --locked --target "$triple" --profile "$profile" --bins
  run_target() {
    mkdir -p "artifacts/$1"
    "target/$triple/$profile/$1" -artifact_prefix="artifacts/$1/" "corpus/$1" "$seeds/$1" "${@:2}"
  }
fi

failed=0
for target in $(sed -n 's/^name = "\(.*\)"$/\1/p' Cargo.toml | grep -v '^wipinch-fuzz$'); do
  mkdir -p "corpus/$target"
  echo "== fuzz $target (${SECONDS_EACH} s)"
  if ! run_target "$target" -max_total_time="$SECONDS_EACH" -rss_limit_mb=2048 -timeout=10 \
      -max_len=1048576 -print_final_stats=0 2>&1 | grep -E "^(Done|==|SUMMARY)|panicked|deadly|crash-|timeout-|oom-"; then
    :
  fi
  if compgen -G "artifacts/$target/*" >/dev/null; then
    echo "fuzz $target: found failing inputs in fuzz/artifacts/$target/"
    failed=1
  fi
done
exit "$failed"
