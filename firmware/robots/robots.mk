# firmware/robots: URDF files (the source of truth) -> generated C tables in $(BUILD)/gen/robots:
# ks_robot_<name> for each firmware/robots/<name>.urdf (whose <robot name> must be <name>), and
# the registry ks_robots[] / ks_robot_find() declared in firmware/robots/ks_robots.h.
ROBOT_URDF := $(sort $(wildcard firmware/robots/*.urdf))
ROBOTS := $(basename $(notdir $(ROBOT_URDF)))
ROBOT_GEN := $(BUILD)/gen/robots
ROBOT_C := $(patsubst %,$(ROBOT_GEN)/%.c,$(ROBOTS)) $(ROBOT_GEN)/ks_robots.c
INCLUDES += -Ifirmware/robots

$(ROBOT_GEN)/%.c: firmware/robots/%.urdf $(URDFGEN)
	@mkdir -p $(@D)
	$(URDFGEN) --expect-name $* $< $@

# The registry changes only when the list of robots does: robots.list is rewritten only then.
$(ROBOT_GEN)/robots.list: FORCE
	@mkdir -p $(@D)
	@echo '$(ROBOTS)' | cmp -s - $@ || echo '$(ROBOTS)' > $@

$(ROBOT_GEN)/ks_robots.c: $(ROBOT_GEN)/robots.list $(URDFGEN)
	$(URDFGEN) --registry $@ $(ROBOTS)

# `make robots` generates all tables.
.PHONY: robots
robots: $(ROBOT_C)

# Cortex-M4F cross-check of the generated tables (the arm pattern rule is in firmware/core/core.mk).
ROBOT_ARM_OBJS := $(patsubst %.c,$(BUILD)/arm/%.o,$(ROBOT_C))

$(BUILD)/arm/libksrobots.a: $(ROBOT_ARM_OBJS)
	rm -f $@ && arm-none-eabi-ar rcs $@ $^

ALL_TARGETS += $(BUILD)/arm/libksrobots.a

.PHONY: FORCE
FORCE:
