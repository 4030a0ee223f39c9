# firmware/port/stm32f4: the STM32F405 port (issue 6); for now the bxCAN bit timing, the frame ring
# between interrupts and the loop and the bxCAN driver, host-tested and cross-built for the
# Cortex-M4F (docs/stm32f4.md).
STM32F4_SRC := $(wildcard firmware/port/stm32f4/*.c)
INCLUDES += -Ifirmware/port/stm32f4

$(BUILD)/arm/libksstm32f4.a: $(patsubst %.c,$(BUILD)/arm/%.o,$(STM32F4_SRC))
	rm -f $@ && arm-none-eabi-ar rcs $@ $^

ALL_TARGETS += $(BUILD)/arm/libksstm32f4.a

