#!/usr/bin/env bash
# make flash: writes the STM32F405 image to the board through an ST-Link (SWD) with OpenOCD,
# verifies it and resets the board (docs/stm32f4.md, "Flashing").
#   tools/flash/flash.sh ELF
# Exit status: 0 flashed and verified; 1 OpenOCD failed (no probe, no target, ...); 2 usage.
set -u
elf=${1:-}
[ -n "$elf" ] && [ -f "$elf" ] || { echo "flash: no image '$elf' (make firmware builds build/fw/kinsync-stm32f405.elf)"; exit 2; }
command -v openocd >/dev/null || { echo "flash: no openocd on this machine (make deps installs it)"; exit 2; }
cmd=(openocd -f interface/stlink.cfg -f target/stm32f4x.cfg -c "program $elf verify reset exit")
printf 'flash:'; printf ' %q' "${cmd[@]}"; echo
log=$(mktemp)
trap 'rm -f "$log"' EXIT
"${cmd[@]}" >"$log" 2>&1
rc=$?
if [ $rc -eq 0 ]; then
  grep -E "Verified OK|wrote" "$log" | sed 's/^/flash: /'
  echo "flash: done, the board was reset"
  exit 0
fi
if grep -q "open failed" "$log"; then
  echo "flash: no ST-Link probe found (OpenOCD: 'open failed'). Plug the ST-Link into USB and its SWD"
  echo "flash: lines into the board (SWDIO PA13, SWCLK PA14, GND, 3.3 V to VAPP, NRST), then run make flash again."
elif grep -qiE "unable to connect|init mode failed|Error connecting DP|target voltage may be too low" "$log"; then
  echo "flash: the ST-Link found no STM32 on its SWD lines: check the wiring and that the board is powered."
else
  echo "flash: OpenOCD failed (exit status $rc):"
fi
tail -n 5 "$log" | sed 's/^/flash| /'
exit 1
