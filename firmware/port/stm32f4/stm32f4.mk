# firmware/port/stm32f4: the STM32F405 port (issue 6); for now the bxCAN bit timing, the frame ring
# between interrupts and the loop and the bxCAN driver, host-tested and cross-built for the
# Cortex-M4F (docs/stm32f4.md).
STM32F4_SRC := $(wildcard firmware/port/stm32f4/*.c)
INCLUDES += -Ifirmware/port/stm32f4

$(BUILD)/arm/libksstm32f4.a: $(patsubst %.c,$(BUILD)/arm/%.o,$(STM32F4_SRC))
	rm -f $@ && arm-none-eabi-ar rcs $@ $^

ALL_TARGETS += $(BUILD)/arm/libksstm32f4.a

# The image: startup, linker script and main under target/ (target-only: not in the host tests).
# make firmware -> build/fw/kinsync-stm32f405.{elf,bin,hex,map} and the size report.
FW_IMAGE := $(BUILD)/fw/kinsync-stm32f405
FW_TARGET_SRC := $(wildcard firmware/port/stm32f4/target/*.c)
FW_LD := firmware/port/stm32f4/target/stm32f405.ld
HSE_HZ ?= 8000000
$(BUILD)/arm/firmware/port/stm32f4/target/main.o: ARM_CFLAGS += -DKS_HSE_HZ=$(HSE_HZ)u

$(FW_IMAGE).elf: $(patsubst %.c,$(BUILD)/arm/%.o,$(FW_TARGET_SRC)) $(BUILD)/arm/libksstm32f4.a $(FW_LD)
	@mkdir -p $(@D)
	$(ARM_CC) -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -nostartfiles -T $(FW_LD) \
	  -Wl,--gc-sections -Wl,--fatal-warnings -Wl,-Map=$(FW_IMAGE).map -o $@ $(filter %.o %.a,$^)

$(FW_IMAGE).bin: $(FW_IMAGE).elf
	arm-none-eabi-objcopy -O binary $< $@
$(FW_IMAGE).hex: $(FW_IMAGE).elf
	arm-none-eabi-objcopy -O ihex $< $@

.PHONY: firmware
firmware: $(FW_IMAGE).elf $(FW_IMAGE).bin $(FW_IMAGE).hex
	@echo "kinsync-stm32f405 (text = flash; data + bss = SRAM, the stack above them in SRAM):" && $(ARM_SIZE) $(FW_IMAGE).elf

ALL_TARGETS += $(FW_IMAGE).elf $(FW_IMAGE).bin $(FW_IMAGE).hex
