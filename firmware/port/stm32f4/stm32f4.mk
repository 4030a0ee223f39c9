# firmware/port/stm32f4: the STM32F405 port (docs/stm32f4.md): drivers host-tested and cross-built
# for the Cortex-M4F, and the two images that run firmware/app on the MCU.
STM32F4_SRC := $(wildcard firmware/port/stm32f4/*.c)
INCLUDES += -Ifirmware/port/stm32f4

$(BUILD)/arm/libksstm32f4.a: $(patsubst %.c,$(BUILD)/arm/%.o,$(STM32F4_SRC))
	rm -f $@ && arm-none-eabi-ar rcs $@ $^

ALL_TARGETS += $(BUILD)/arm/libksstm32f4.a

# The images: startup, linker script, main and board under target/ (target-only: not in the host
# tests), the same app; the board's bus differs: bxCAN (kinsync-stm32f405) or SLCAN on USART1 for
# QEMU's netduinoplus2, which models no bxCAN (kinsync-stm32f405-qemu).
# make firmware -> build/fw/kinsync-stm32f405{,-qemu}.{elf,bin,hex,map} and the size report.
FW_IMAGE := $(BUILD)/fw/kinsync-stm32f405
FW_QEMU_IMAGE := $(BUILD)/fw/kinsync-stm32f405-qemu
FW_COMMON_SRC := $(addprefix firmware/port/stm32f4/target/,startup.c main.c board.c no_heap.c stack.c fault.c watchdog.c)
FW_LD := firmware/port/stm32f4/target/stm32f405.ld
FW_LIBS := $(addprefix $(BUILD)/arm/,libksstm32f4.a libksslcan.a libksapp.a libkscanopen.a libkslink.a \
                                    libksbus.a libkscore.a libksrobots.a)
HSE_HZ ?= 8000000
FW_RATE_HZ ?= 100
# The rig's image: QEMU takes about 45 us per byte it hands USART1 (one byte per main-loop round,
# about 22 kB/s), and a SYNC to the last drive's feedback takes 18 to 40 ms through the rig: 10 Hz,
# planning at 85 % of the period, not 60 % (docs/stm32f4.md). A drive is silent after 10 periods
# without feedback, as in the posix rig (tests/hil/rig_common.sh). Poses are stale after 1000 ms
# (the gateway's own limit), not 200: on a loaded host that serial line lagged by 60-146 ms for
# seconds at a time, and the image held on stale poses with 500 ms in 3 of 5 runs (docs/stm32f4.md).
FW_QEMU_RATE_HZ ?= 10
FW_QEMU_DEADLINE_PCT ?= 85
FW_QEMU_SILENT_PERIODS ?= 10
FW_QEMU_POSE_TIMEOUT_MS ?= 1000
FW_MAIN_FLAGS := -DKS_HSE_HZ=$(HSE_HZ)u -DKS_RATE_HZ=$(FW_RATE_HZ)u
FW_QEMU_MAIN_FLAGS := -DKS_RATE_HZ=$(FW_QEMU_RATE_HZ)u -DKS_DEADLINE_PERCENT=$(FW_QEMU_DEADLINE_PCT)u \
                      -DKS_SILENT_PERIODS=$(FW_QEMU_SILENT_PERIODS)u -DKS_POSE_TIMEOUT_MS=$(FW_QEMU_POSE_TIMEOUT_MS)u
# each main's flags in a file rewritten only when they change, so a new value rebuilds it
$(BUILD)/arm/%.flags: FORCE
	@mkdir -p $(@D) && echo '$(FLAGS)' | cmp -s - $@ || echo '$(FLAGS)' >$@
$(BUILD)/arm/main.flags: FLAGS = $(FW_MAIN_FLAGS)
$(BUILD)/arm/main-qemu.flags: FLAGS = $(FW_QEMU_MAIN_FLAGS)
$(BUILD)/arm/firmware/port/stm32f4/target/main.o: ARM_CFLAGS += $(FW_MAIN_FLAGS)
$(BUILD)/arm/firmware/port/stm32f4/target/main.o: $(BUILD)/arm/main.flags
$(BUILD)/arm/firmware/port/stm32f4/target/main-qemu.o: firmware/port/stm32f4/target/main.c $(BUILD)/arm/main-qemu.flags | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CFLAGS) $(FW_QEMU_MAIN_FLAGS) $(INCLUDES) -MMD -MP -c $< -o $@

FW_LINK = $(ARM_CC) -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -nostartfiles --specs=nano.specs \
  -T $(FW_LD) -Wl,--gc-sections -Wl,--fatal-warnings -Wl,-Map=$(basename $@).map -o $@ $(filter %.o,$^) \
  -Wl,--start-group $(filter %.a,$^) -lm -Wl,--end-group

$(FW_IMAGE).elf: $(patsubst %.c,$(BUILD)/arm/%.o,$(FW_COMMON_SRC) firmware/port/stm32f4/target/bus_bxcan.c) $(FW_LIBS) $(FW_LD)
	@mkdir -p $(@D)
	$(FW_LINK)
$(FW_QEMU_IMAGE).elf: $(patsubst %.c,$(BUILD)/arm/%.o,$(filter-out %/main.c,$(FW_COMMON_SRC)) \
                        firmware/port/stm32f4/target/main-qemu.c firmware/port/stm32f4/target/bus_slcan.c) $(FW_LIBS) $(FW_LD)
	@mkdir -p $(@D)
	$(FW_LINK)

# make bench's image (tools/bench/image_bench.py): the planner period and its parts timed on the target
FW_BENCH_IMAGE := $(BUILD)/fw/kinsync-stm32f405-bench
$(FW_BENCH_IMAGE).elf: $(patsubst %.c,$(BUILD)/arm/%.o,$(filter-out %/main.c,$(FW_COMMON_SRC)) \
                         $(addprefix firmware/port/stm32f4/target/,bench_main.c bench_parts.c bus_slcan.c)) $(FW_LIBS) $(FW_LD)
	@mkdir -p $(@D)
	$(FW_LINK)

$(BUILD)/fw/%.bin: $(BUILD)/fw/%.elf
	arm-none-eabi-objcopy -O binary $< $@
$(BUILD)/fw/%.hex: $(BUILD)/fw/%.elf
	arm-none-eabi-objcopy -O ihex $< $@

FW_OUTPUTS := $(foreach i,$(FW_IMAGE) $(FW_QEMU_IMAGE),$(i).elf $(i).bin $(i).hex)
.PHONY: firmware
firmware: $(FW_OUTPUTS)
	@for e in $(FW_IMAGE).elf $(FW_QEMU_IMAGE).elf; do $(ARM_SIZE) $$e | awk -v e=$$e 'NR == 2 { \
	  printf "%s: flash %d bytes (text %d + data %d) of 1048576; SRAM %d bytes (data %d + bss %d) of 131072,", \
	    e, $$1 + $$2, $$1, $$2, $$2 + $$3, $$2, $$3; \
	  printf " %d above them for the stack (its high-water mark: the image says it each second, make bench measures it)\n", \
	    131072 - $$2 - $$3 }'; done

ALL_TARGETS += $(FW_OUTPUTS) $(FW_BENCH_IMAGE).elf

# make flash: the board's image through an ST-Link with OpenOCD (tools/flash/flash.sh)
.PHONY: flash
flash: $(FW_IMAGE).elf | $(DEPS_STAMP)
	tools/flash/flash.sh $(FW_IMAGE).elf
