#!/usr/bin/env bash
# The shape criterion's verdicts against its tolerance and the settle length (issue 36).
set -euo pipefail
W=${WIPINCH:-wipinch}
for t in 0.05 0.1 0.2 0.3; do
  $W experiments --shape-tolerance $t --json > exp-$t.json
done
$W experiments --json > exp-feet.json
for s in 1 3 10; do
  printf '[motion]\nsettle_s = %s\n[criteria.shape]\ntolerance = 0.1\n' $s > settle-$s.toml
  $W sweep settle-$s.toml --strip-length 10cm,15cm,20cm --finger-gap 3cm,4cm,5cm --json > settle-$s.json
done
for seg in 1mm 0.25mm; do
  $W experiments --shape-tolerance 0.1 --segment-length $seg --json > exp-0.1-$seg.json
done
