#!/usr/bin/env bash
# The STM32F405 image boots in QEMU's netduinoplus2 (an STM32F405) and prints its banner on USART1
# (QEMU's first serial port). QEMU models no RCC (it reads all zero), so the banner must say so and
# that the image runs as at 168 MHz, as QEMU's CPU and SysTick do. Then the 100 Hz SysTick period
# must count: "periods 200" about 2 s after the banner (1 to 6 s: a period ten times off fails,
# a slow machine does not). Finds the image under $BUILD (default build).
set -u
ELF=${BUILD:-build}/fw/kinsync-stm32f405.elf
[ -f "$ELF" ] || { echo "FAIL: no $ELF (make firmware)"; exit 1; }
command -v qemu-system-arm >/dev/null || { echo "FAIL: no qemu-system-arm (make deps installs it)"; exit 1; }
tmp=$(mktemp -d)
trap 'kill "$qemu" 2>/dev/null; rm -rf "$tmp"' EXIT
qemu-system-arm -M netduinoplus2 -display none -monitor none -serial "file:$tmp/usart1" -kernel "$ELF" \
  >"$tmp/qemu.log" 2>&1 &
qemu=$!
want="kinsync-stm32f405: boot (reset: none recorded; clock: no RCC (an emulator), 168 MHz)"
t_banner=""
for _ in $(seq 200); do
  kill -0 "$qemu" 2>/dev/null || break
  if [ -z "$t_banner" ] && grep -q "MHz)" "$tmp/usart1" 2>/dev/null; then
    grep -qF "$want" "$tmp/usart1" || { echo "FAIL: banner '$(head -n1 "$tmp/usart1")', want '$want'"; exit 1; }
    t_banner=$EPOCHREALTIME
  fi
  if [ -n "$t_banner" ] && grep -q "periods 200" "$tmp/usart1"; then
    dt=$(awk -v a="$t_banner" -v b="$EPOCHREALTIME" 'BEGIN { printf "%.1f", b - a }')
    if awk -v d="$dt" 'BEGIN { exit !(d >= 1 && d <= 6) }'; then
      echo "ok: $want; 200 periods in $dt s"
      exit 0
    fi
    echo "FAIL: 200 periods took $dt s (want about 2 s at 100 Hz)"
    exit 1
  fi
  sleep 0.1
done
echo "FAIL: within 20 s no banner and 200 periods on USART1: $(head -c 300 "$tmp/usart1" 2>/dev/null); qemu: $(tail -3 "$tmp/qemu.log")"
exit 1
