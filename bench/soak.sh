#!/usr/bin/env bash
# Soak: the simulated user test on repeat in one process (`deixis simulate`: each user a whole
# graph built, run on the virtual clock and torn down) for at least MINUTES of wall time, with the
# process's resident memory and open file descriptors sampled every 5 s. Prints the samples'
# summary: the growth from the end of the first minute (warm-up: models loaded, allocator pools
# grown) to the end, per hour of virtual time.
# Usage: bench/soak.sh [MINUTES] [DEIXIS]   (default 10 minutes, build/deploy/deixis)
set -u
minutes="${1:-10}"
src="$(cd "$(dirname "$0")/.." && pwd)"
deixis="${2:-$src/build/deploy/deixis}"
tmp=$(mktemp -d); trap 'kill $pid 2>/dev/null; rm -rf "$tmp"' EXIT
# More users than the minutes allow; the run is stopped when they have passed. The growth includes
# what simulate keeps of each user for its final table (a score: some hundred bytes a user).
"$deixis" simulate --users 20000 --seed 7 --out "$tmp/users" >"$tmp/sim.txt" 2>&1 &
pid=$!
start=$(date +%s)
samples="$tmp/samples.tsv"
while kill -0 $pid 2>/dev/null; do
  now=$(date +%s)
  rss=$(awk '/^VmRSS/ {print $2}' /proc/$pid/status 2>/dev/null)
  fds=$(ls /proc/$pid/fd 2>/dev/null | wc -l)
  users=$(ls "$tmp/users" 2>/dev/null | wc -l)
  [ -n "$rss" ] && printf '%d\t%s\t%s\t%s\n' $((now - start)) "$rss" "$fds" "$users" >>"$samples"
  [ $((now - start)) -ge $((minutes * 60)) ] && break
  sleep 5
  # Each user's folder is kept by simulate; only the newest few are needed, not the disk (the
  # ones being written are among the newest).
  ls -dt "$tmp"/users/user_* 2>/dev/null | tail -n +9 | xargs -r rm -rf
done
kill $pid 2>/dev/null; wait $pid 2>/dev/null
awk -F'\t' -v m="$minutes" '
  NR == 1 { first_rss = $2; first_fd = $3 }
  $1 >= 60 && !warm { warm = 1; w_t = $1; w_rss = $2; w_fd = $3; w_users = $4 }
  { if ($2 > max_rss) max_rss = $2; if ($3 > max_fd) max_fd = $3; t = $1; rss = $2; fd = $3 }
  END {
    printf "soak: %d s of wall time, %d samples\n", t, NR
    printf "resident memory: %.1f MB at start, %.1f MB after the first minute, %.1f MB at the end (max %.1f): %+.1f MB since the first minute\n", first_rss/1024, w_rss/1024, rss/1024, max_rss/1024, (rss - w_rss)/1024
    printf "open file descriptors: %d at start, %d after the first minute, %d at the end (max %d): %+d\n", first_fd, w_fd, fd, max_fd, fd - w_fd
  }' "$samples"
# Users run: simulate numbers them from 1 (the folders that were kept name the last ones).
last=$(ls "$tmp/users" 2>/dev/null | sed 's/user_0*//' | sort -n | tail -1)
echo "users run: about ${last:-?} (each a whole graph on the virtual clock, ~40 s of it: about $(( ${last:-0} * 40 / 3600 )) hours)"
