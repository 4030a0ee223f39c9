#!/usr/bin/env bash
# KS_RING_INIT's compile-time checks (firmware/port/stm32f4/ks_ring.h): a ring of 64 items compiles;
# one of 48 (not a power of two), or whose storage is not its capacity's, does not, and says why.
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0

# ring ITEMS CAPACITY: compiles a ring on ITEMS bytes of storage, said to hold CAPACITY
ring() {
  printf '#include "ks_ring.h"\nstatic ks_ring r;\nstatic unsigned char s[%s];\nvoid f(void);\nvoid f(void) { KS_RING_INIT(&r, s, %su); }\n' "$1" "$2" >"$tmp/r.c"
  gcc -std=c11 -Wall -Wextra -Werror -Ifirmware/port/stm32f4 -c "$tmp/r.c" -o "$tmp/r.o" 2>"$tmp/err"
}
expect_refused() {
  if ring "$1" "$2"; then echo "FAIL: a ring of $1 items said to hold $2 compiled"; fails=$((fails + 1));
  elif ! grep -qF "$3" "$tmp/err"; then echo "FAIL: ring $1/$2: no \"$3\" in: $(<"$tmp/err")"; fails=$((fails + 1)); fi
}
ring 64 64 || { echo "FAIL: a ring of 64 items did not compile: $(<"$tmp/err")"; fails=$((fails + 1)); }
expect_refused 48 48 "ring capacity: a power of two"
expect_refused 0 0 "ring capacity: a power of two"
expect_refused 64 32 "ring storage: capacity items"
echo "test_ring_capacity: $fails failures"
[ $fails -eq 0 ]
