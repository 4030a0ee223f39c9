#!/usr/bin/env bash
# make flash's script (tools/flash/flash.sh) on a machine with no ST-Link: it prints the exact
# OpenOCD command, then says that no probe was found and how to connect one, exit status 1; and
# an image that does not exist: a clear message, exit status 2. Finds the image under $BUILD.
set -u
elf=${BUILD:-build}/fw/kinsync-stm32f405.elf
fails=0
check() { if eval "$2"; then echo "ok   $1"; else echo "FAIL $1"; fails=$((fails + 1)); fi; }
out=$(tools/flash/flash.sh "$elf" 2>&1); rc=$?
check "no probe: exit status 1 (got $rc)" '[ $rc -eq 1 ]'
check "no probe: the command is printed" 'grep -qF "flash: openocd -f interface/stlink.cfg -f target/stm32f4x.cfg -c program\ $elf\ verify\ reset\ exit" <<<"$out"'
check "no probe: says so and how to connect one" 'grep -q "no ST-Link probe found" <<<"$out" && grep -q "SWDIO PA13, SWCLK PA14" <<<"$out"'
out=$(tools/flash/flash.sh build/no-such.elf 2>&1); rc=$?
check "no image: exit status 2 (got $rc)" '[ $rc -eq 2 ]'
check "no image: names it and the fix" 'grep -qF "flash: no image '"'"'build/no-such.elf'"'"' (make firmware builds" <<<"$out"'
[ $fails -eq 0 ]
