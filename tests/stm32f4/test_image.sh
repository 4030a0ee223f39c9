#!/usr/bin/env bash
# The STM32F405 image boots in QEMU's netduinoplus2 (an STM32F405) and prints its banner on USART1
# (QEMU's first serial port). QEMU models no RCC (it reads all zero), so the banner must say so and
# that the image runs as at 168 MHz, as QEMU's CPU and SysTick do. Finds the image under $BUILD.
set -u
ELF=${BUILD:-build}/fw/kinsync-stm32f405.elf
[ -f "$ELF" ] || { echo "FAIL: no $ELF (make firmware)"; exit 1; }
command -v qemu-system-arm >/dev/null || { echo "FAIL: no qemu-system-arm (make deps installs it)"; exit 1; }
tmp=$(mktemp -d)
trap 'kill "$qemu" 2>/dev/null; rm -rf "$tmp"' EXIT
qemu-system-arm -M netduinoplus2 -display none -monitor none -serial "file:$tmp/usart1" -kernel "$ELF" \
  >"$tmp/qemu.log" 2>&1 &
qemu=$!
for _ in $(seq 100); do
  if grep -q "kinsync-stm32f405: boot" "$tmp/usart1" 2>/dev/null && grep -q "MHz)" "$tmp/usart1"; then
    want="kinsync-stm32f405: boot (reset: none recorded; clock: no RCC (an emulator), 168 MHz)"
    grep -qF "$want" "$tmp/usart1" && { echo "ok: $want"; exit 0; }
    echo "FAIL: banner '$(head -n1 "$tmp/usart1")', want '$want'"
    exit 1
  fi
  kill -0 "$qemu" 2>/dev/null || break
  sleep 0.1
done
echo "FAIL: no banner on USART1 within 10 s; USART1: $(head -c 200 "$tmp/usart1" 2>/dev/null); qemu: $(tail -3 "$tmp/qemu.log")"
exit 1
