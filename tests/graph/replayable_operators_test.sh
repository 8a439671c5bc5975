#!/usr/bin/env bash
# Operators read time and randomness only through their context (ctx.NowNs(), ctx.rng()), and
# start no threads: what a capture records of each invocation is then all that decides what the
# operator emits, and exact replay can hold it to that. This test reads the operators' sources for
# any other clock, generator or thread; a line that needs one for something that never reaches a
# message (a stage's wall time for `deixis segment`) says so with `replay-safe:` and why.
# It first checks itself: a source with each forbidden read must be caught.
set -u
src="$1"
pattern='steady_clock|system_clock|high_resolution_clock|::now\(\)|random_device|(^|[^_[:alnum:]])s?rand\(|[^_[:alnum:]]time\((nullptr|NULL|0)\)|clock_gettime|gettimeofday|std::(j?thread|async)[^_[:alnum:]]|sleep_for|sleep_until|pthread_create'
scan() {  # prints the offending lines of the files under $1
  grep -rnE --include='*.cc' --include='*.h' "$pattern" "$1" | grep -v '_test\.cc:' | grep -v 'replay-safe:'
}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/op"
i=0
for bad in 'auto t = std::chrono::steady_clock::now();' 'int64_t ns = Clock::now().time_since_epoch().count();' \
           'std::random_device rd;' 'int r = rand();' 'srand(7);' 'const long s = time(nullptr);' \
           'clock_gettime(CLOCK_MONOTONIC, &ts);' 'gettimeofday(&tv, nullptr);' 'std::thread worker(run);' \
           'std::this_thread::sleep_for(std::chrono::milliseconds(5));' 'auto f = std::async(work);'; do
  i=$((i + 1))
  printf '#include <x>\nvoid F() {\n  %s\n}\n' "$bad" >"$tmp/op/bad$i.cc"
done
caught=$(scan "$tmp/op" | wc -l)
if [ "$caught" -ne "$i" ]; then
  echo "FAIL the scan itself: it caught $caught of $i forbidden reads"; scan "$tmp/op"; exit 1
fi
printf 'int64_t t = ctx.NowNs();\nauto& g = ctx.rng();\nint operand(int x);\nint64_t runtime(nullptr_t);\n' >"$tmp/op/good.cc"
if [ -n "$(scan "$tmp/op" | grep good.cc)" ]; then echo "FAIL the scan itself: it flags reads through the context"; exit 1; fi
echo "ok   the scan catches each of $i forbidden reads and lets the context's through"

found=$(scan "$src/operators")
if [ -n "$found" ]; then
  echo "FAIL operators read time, randomness or threads other than through their context:"
  echo "$found"
  exit 1
fi
echo "ok   every operator reads time and randomness through its context only ($(find "$src/operators" -name '*.cc' ! -name '*_test.cc' | wc -l) sources read)"
