#!/usr/bin/env bash
# Runs an apfplan sweep as N shards with GNU parallel (Debian package `parallel`), on this
# machine or spread over hosts with --sshloginfile, and merges the shard databases.
set -euo pipefail

usage() {
  cat <<'EOF'
usage: tools/sweep-parallel.sh [options] SWEEP.json OUT_DIR

Runs SWEEP.json as N shards with GNU parallel, shard I as
  apfplan sweep SWEEP.json --out OUT_DIR/shards/I-of-N --shard I/N [--jobs J]
and then merges the shard databases into OUT_DIR/sweep.sqlite (apfplan merge). Rerunning the
same command resumes: every shard skips the runs its database already has, and the merge
keeps each run once. The merged database holds the same runs and metrics as an unsharded
`apfplan sweep SWEEP.json --out DIR`.

  -n N              number of shards (default 2)
  -P P              shards running at once (default: N on this machine; with
                    --sshloginfile, K on a host listed as "K/host", else one per CPU core)
  -j J              --jobs of each shard (default: this machine's hardware threads / P, at
                    least 1; with --sshloginfile, 1: one single-threaded shard per slot)
  --sshloginfile F  spread the shards over the hosts listed in F (GNU parallel's format; ":"
                    is this machine). Every host must see the apfplan binary, SWEEP.json, its
                    scenarios and OUT_DIR at the same absolute paths (a shared file system);
                    each shard writes only its own OUT_DIR/shards/I-of-N/sweep.sqlite.
  --apfplan PATH    the apfplan binary (default: $APFPLAN, else apfplan on PATH)
  -h, --help        this text

Exit codes: 0 every shard finished and the merge succeeded, 1 a shard or the merge failed
(the shards that finished are merged anyway), 2 bad arguments or a bad sweep file.
Afterwards: apfplan export OUT_DIR --csv; apfplan sweep-report OUT_DIR.
EOF
}

die() {
  echo "sweep-parallel.sh: $1" >&2
  exit "${2:-2}"
}

shards=2
at_once=""
jobs=""
sshloginfile=""
apfplan="${APFPLAN:-}"
while [ $# -gt 0 ]; do
  case "$1" in
    -n) [ $# -ge 2 ] || die "-n needs a value"; shards="$2"; shift 2 ;;
    -P) [ $# -ge 2 ] || die "-P needs a value"; at_once="$2"; shift 2 ;;
    -j) [ $# -ge 2 ] || die "-j needs a value"; jobs="$2"; shift 2 ;;
    --sshloginfile) [ $# -ge 2 ] || die "--sshloginfile needs a value"; sshloginfile="$2"; shift 2 ;;
    --apfplan) [ $# -ge 2 ] || die "--apfplan needs a value"; apfplan="$2"; shift 2 ;;
    -h | --help) usage; exit 0 ;;
    --) shift; break ;;
    -*) usage >&2; die "unknown option '$1'" ;;
    *) break ;;
  esac
done
[ $# -eq 2 ] || { usage >&2; die "need SWEEP.json and OUT_DIR"; }

is_count() { [[ "$1" =~ ^[1-9][0-9]*$ ]]; }
is_count "$shards" || die "-n: expected a positive integer, got '$shards'"
[ -z "$at_once" ] || is_count "$at_once" || die "-P: expected a positive integer, got '$at_once'"
[ -z "$jobs" ] || is_count "$jobs" || die "-j: expected a positive integer, got '$jobs'"
[ -z "$sshloginfile" ] || [ -r "$sshloginfile" ] || die "--sshloginfile: cannot read '$sshloginfile'"
command -v parallel > /dev/null || die "GNU parallel not found (Debian: apt-get install parallel)"
[ -n "$apfplan" ] || apfplan="$(command -v apfplan || true)"
if [ -z "$apfplan" ] || [ ! -x "$apfplan" ]; then
  die "apfplan binary not found (use --apfplan PATH or \$APFPLAN)"
fi
apfplan="$(realpath "$apfplan")"
[ -r "$1" ] || die "cannot read sweep file '$1'"
sweep="$(realpath "$1")"
out="$(realpath -m "$2")"

# The sweep file is checked once here (a one-line error and exit 2) rather than N times.
"$apfplan" sweep "$sweep" --dry-run > /dev/null || exit 2

parallel_args=(--will-cite --line-buffer --tagstring "shard {}/$shards")
if [ -n "$sshloginfile" ]; then
  parallel_args+=(--sshloginfile "$sshloginfile" --workdir "$PWD")
  # -j would override the "K/host" counts of the file, so it is passed only when asked for.
  [ -z "$at_once" ] || parallel_args+=(-j "$at_once")
  jobs="${jobs:-1}"
else
  at_once="${at_once:-$shards}"
  if [ -z "$jobs" ]; then
    cores="$(nproc 2> /dev/null || echo 1)"
    jobs=$((cores / at_once))
    [ "$jobs" -ge 1 ] || jobs=1
  fi
  parallel_args+=(-j "$at_once")
fi
jobs_args=()
[ -z "$jobs" ] || jobs_args=(--jobs "$jobs")

mkdir -p "$out/shards"
status=0
# -q keeps each argument one word on the (remote) shell, whatever the paths hold.
parallel "${parallel_args[@]}" -q "$apfplan" sweep "$sweep" --out "$out/shards/{}-of-$shards" \
  --shard "{}/$shards" "${jobs_args[@]}" ::: $(seq 1 "$shards") || status=1

databases=()
for i in $(seq 1 "$shards"); do
  db="$out/shards/$i-of-$shards/sweep.sqlite"
  if [ -f "$db" ]; then databases+=("$db"); else echo "sweep-parallel.sh: no database for shard $i/$shards" >&2; status=1; fi
done
if [ ${#databases[@]} -gt 0 ]; then
  "$apfplan" merge "$out/sweep.sqlite" "${databases[@]}" || status=1
fi
exit "$status"
