# firmware/link: host-link codec (commands, task setup, object poses, telemetry, faults), pose
# reassembly and task-setup accumulator; layouts from firmware/bus/kinsync.dbc (checked by tests/bus).
LINK_SRC := $(wildcard firmware/link/*.c)
INCLUDES += -Ifirmware/link

$(BUILD)/arm/libkslink.a: $(patsubst %.c,$(BUILD)/arm/%.o,$(LINK_SRC))
	rm -f $@ && arm-none-eabi-ar rcs $@ $^

ALL_TARGETS += $(BUILD)/arm/libkslink.a
