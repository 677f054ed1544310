#!/usr/bin/env bash
# Kill and resume: a trace killed at random moments and resumed with --resume must give the rows
# of the trace that was never killed (every column but wall_s, to the last printed digit). The
# trace is the Isogai case's natural trace on a 33 x 9 slab (12 points, a few seconds). Each trial
# starts a fresh trace, kills it with SIGKILL (odd trials) or SIGTERM (even) after a random delay
# within the reference run's wall time, then resumes it, killing the resumed run too on every
# third trial, then resumes it until it completes. Writes bench/results/kill_resume.json.
# Usage: bench/kill_resume.sh [build dir] [trials]   (e.g. build/test 20)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
trials=${2:-20}
bin="$build/src/aerohopf"
cmake --build "$build" --target aerohopf > /dev/null
mkdir -p bench/results out
work=out/bench_kill_resume
rm -rf "$work"
mkdir -p "$work"
args=(-q trace examples/isogai/isogai.toml --set grid.n_around=33 --set grid.n_normal=9
      --set trace.method=natural --set trace.flow_ahead=false --set trace.max_points=12)
rows() { cut -d, -f1-13 "$1/boundary.csv"; }  # wall_s (column 14) is a timing

start=$(date +%s.%N)
"$bin" "${args[@]}" --out "$work/reference" > /dev/null
ref_s=$(printf "%.3f" "$(echo "$(date +%s.%N) - $start" | bc)")
rows "$work/reference" > "$work/reference.rows"
echo "kill_resume: reference trace $(($(wc -l < "$work/reference.rows") - 1)) points in ${ref_s} s"

identical=0
kills=0
records=()
for trial in $(seq 1 "$trials"); do
  out="$work/trial_$trial"
  sig=KILL
  [ $((trial % 2)) -eq 0 ] && sig=TERM
  delay=$(awk -v s="$RANDOM" -v t="$ref_s" 'BEGIN { srand(s); printf "%.3f", 0.1 + rand() * t }')
  "$bin" "${args[@]}" --out "$out" > "$out.log" 2>&1 &
  pid=$!
  sleep "$delay"
  kill -s "$sig" "$pid" 2> /dev/null && kills=$((kills + 1)) || true
  { wait "$pid"; } 2> /dev/null || true
  at_kill=0
  [ -f "$out/boundary.csv" ] && at_kill=$(($(wc -l < "$out/boundary.csv") - 1))
  resumes=0
  if [ $((trial % 3)) -eq 0 ]; then  # kill the first resumed run too
    "$bin" "${args[@]}" --out "$out" --resume >> "$out.log" 2>&1 &
    pid=$!
    sleep "$(awk -v s="$RANDOM" -v t="$ref_s" 'BEGIN { srand(s); printf "%.3f", 0.1 + rand() * t / 2 }')"
    kill -s "$sig" "$pid" 2> /dev/null && kills=$((kills + 1)) || true
    { wait "$pid"; } 2> /dev/null || true
    resumes=1
  fi
  until "$bin" "${args[@]}" --out "$out" --resume >> "$out.log" 2>&1; do
    resumes=$((resumes + 1))
    if [ "$resumes" -gt 5 ]; then echo "kill_resume: trial $trial does not complete (see $out.log)"; break; fi
  done
  resumes=$((resumes + 1))
  same=false
  if [ -f "$out/boundary.csv" ] && cmp -s <(rows "$out") "$work/reference.rows"; then
    same=true
    identical=$((identical + 1))
  fi
  echo "kill_resume: trial $trial: SIG$sig after ${delay} s with $at_kill points written, $resumes resume(s), rows identical: $same"
  records+=("{\"trial\": $trial, \"signal\": \"SIG$sig\", \"delay_s\": $delay, \"points_at_kill\": $at_kill, \"resumes\": $resumes, \"identical\": $same}")
done
json="bench/results/kill_resume.json"
{
  echo "{"
  echo "  \"case\": \"examples/isogai/isogai.toml, 33 x 9 slab, natural trace, 12 points\","
  echo "  \"reference_s\": $ref_s,"
  echo "  \"trials\": $trials,"
  echo "  \"kills_delivered\": $kills,"
  echo "  \"identical\": $identical,"
  echo "  \"runs\": ["
  for i in "${!records[@]}"; do
    sep=","
    [ "$i" -eq $((${#records[@]} - 1)) ] && sep=""
    echo "    ${records[$i]}$sep"
  done
  echo "  ]"
  echo "}"
} > "$json"
echo "kill_resume: $identical of $trials killed traces resumed to the reference rows; wrote $json"
[ "$identical" -eq "$trials" ]
