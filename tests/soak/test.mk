# tests/soak: days of the firmware loop on a virtual clock, every period checked (tests/soak/soak_main.c).
# Optimized build (rel): make test runs 3 simulated days (tests/soak/test_soak.sh); make soak
# SOAK_DAYS=N [SOAK_SEED=S] runs longer with a progress line every 6 simulated hours.
SOAK := $(BUILD)/rel/tests/soak/kinsync-soak
SOAK_DAYS ?= 30
SOAK_SEED ?= 1

$(BUILD)/rel/tests/soak/%.o: INCLUDES += -Itools/jointsim -Itests/common
$(SOAK): $(call objs,rel,tests/soak/soak_main.c tests/soak/soak_bus.c tests/soak/soak_check.c tools/jointsim/drive.c $(FW_SRC))
	$(CC) -o $@ $^ -lm

TESTS += tests/soak/test_soak.sh
TEST_DEPS += $(SOAK)

.PHONY: soak
soak: $(SOAK)
	$(SOAK) --days $(SOAK_DAYS) --seed $(SOAK_SEED) --progress
