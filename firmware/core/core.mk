# firmware/core: the planner, built for the host variants and cross-checked for Cortex-M4F.
CORE_SRC := $(wildcard firmware/core/*.c)

ARM_CC := arm-none-eabi-gcc
ARM_SIZE := arm-none-eabi-size
ARM_CFLAGS := -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard -O2 -Wdouble-promotion -Werror \
              $(filter-out -Werror -Wdouble-promotion,$(FW_WARN)) -ffunction-sections -fdata-sections
CORE_ARM_OBJS := $(patsubst %.c,$(BUILD)/arm/%.o,$(CORE_SRC))

$(BUILD)/arm/%.o: %.c | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_CFLAGS) $(INCLUDES) -MMD -MP -c $< -o $@

$(BUILD)/arm/libkscore.a: $(CORE_ARM_OBJS)
	rm -f $@ && arm-none-eabi-ar rcs $@ $^

ALL_TARGETS += $(BUILD)/arm/libkscore.a
MAKE_SIZE_REPORT = echo "firmware/core for Cortex-M4F (text = code, data + bss = RAM):" && $(ARM_SIZE) -t $(BUILD)/arm/libkscore.a | tail -n 1
# x86 with FMA: the core's fmaf calls (the DLS solve's multiply-adds) become one instruction each in the
# optimized host build; correctly rounded either way, so results do not change (C11: nothing else is fused)
HOST_FMA := $(if $(shell grep -qw fma /proc/cpuinfo 2>/dev/null && echo y),-mfma)
$(patsubst %.c,$(BUILD)/rel/%.o,$(CORE_SRC)): VFLAGS_rel += $(HOST_FMA)

# -O3 for the core on the M4 (measured by make bench: the dual arm's period 6-8 % fewer instructions,
# 2.8 KB more code; make prints the core's size)
$(CORE_ARM_OBJS): ARM_CFLAGS := $(subst -O2,-O3,$(ARM_CFLAGS))
