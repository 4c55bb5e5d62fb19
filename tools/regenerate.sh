#!/usr/bin/env bash
# Regenerates the committed results that README.md and docs/ quote, one command per result,
# then copies their tables into the pages (tools/readme_results.py). Each step prints its wall
# time. Beside each step its wall time on this 2-core machine while other work shared it (an
# idle machine takes about half):
#   tools/regenerate.sh [STEP...]     STEP: paper, train, stress, stress-91817, commonroad, bench;
#                                     none: all
#
#   paper         tools/reproduce.sh: results/paper (refuses a dirty tree)              12 min
#   train         apfplan evaluate scenarios/suites/train.json -> results/suites/train   2 min
#   stress        apfplan stress --count 1000 --seed 1 -> results/stress/seed_1          21 min
#   stress-91817  the same with --seed 91817 -> results/stress/seed_91817                14 min
#   commonroad    tools/commonroad_results.sh: results/commonroad (../shared/commonroad)  90 s
#   bench         tools/bench.sh: results/bench (with nothing else running)             not run here
#
# Each stress folder also gets command.txt: the command, the revision it ran at and its wall
# time (stress.md does not say them).
set -euo pipefail
cd "$(dirname "$0")/.."
steps=("$@")
((${#steps[@]})) || steps=(paper train stress stress-91817 commonroad bench)

timed() {
  local name=$1
  shift
  local start=$SECONDS
  "$@"
  echo "regenerate.sh: $name took $(((SECONDS - start) / 60)) min $(((SECONDS - start) % 60)) s" >&2
}

clean_or_refuse() {
  if [[ -n $(git status --porcelain --untracked-files=normal -- . ':(exclude)results') ]]; then
    echo "regenerate.sh: the tree is dirty; commit first, so that the results name a revision" >&2
    exit 1
  fi
}

stress() {
  local seed=$1 out=results/stress/seed_$1
  local start=$SECONDS
  mkdir -p "$out"
  build/release/apfplan stress --count 1000 --seed "$seed" --out "$out" --jobs 2 >/dev/null
  {
    echo "apfplan stress --count 1000 --seed $seed --out $out --jobs 2"
    echo "revision $(git rev-parse HEAD)"
    echo "wall $((SECONDS - start)) s"
  } >"$out/command.txt"
}

tools/setup.sh release >/dev/null
for step in "${steps[@]}"; do
  case $step in
    paper) timed paper tools/reproduce.sh >/dev/null ;;
    train)
      clean_or_refuse
      timed train build/release/apfplan evaluate scenarios/suites/train.json --out results/suites/train \
        --jobs 2 >/dev/null
      ;;
    stress) clean_or_refuse; timed stress stress 1 ;;
    stress-91817) clean_or_refuse; timed stress-91817 stress 91817 ;;
    commonroad) clean_or_refuse; timed commonroad tools/commonroad_results.sh --no-docs >/dev/null ;;
    bench) clean_or_refuse; timed bench tools/bench.sh >/dev/null ;;
    *) echo "regenerate.sh: unknown step '$step' (paper, train, stress, stress-91817, commonroad, bench)" >&2; exit 2 ;;
  esac
done
python3 tools/readme_results.py
