# tests/fuzz: libFuzzer harnesses (clang-14, -fsanitize=fuzzer,address,undefined), one per decoder and
# state machine that takes outside bytes (docs/fuzzing.md). make test runs each harness of FUZZ_TEST for
# FUZZ_TEST_SECONDS, then replays every crash reproducer of tests/fuzz/regressions/; `make fuzz` runs
# the harnesses of FUZZ (default all) for FUZZ_SECONDS each, growing $(BUILD)/fuzz/corpus/NAME.
FUZZ_CC := clang-14
FUZZ_CXX := clang++-14
FUZZ_DIR := $(BUILD)/fuzz
FUZZ_SAN := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
FUZZ_FLAGS := -O1 -g $(FUZZ_SAN) -fsanitize=fuzzer-no-link

$(FUZZ_DIR)/%.o: %.c | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FW_WARN) $(FUZZ_FLAGS) $(INCLUDES) -MMD -MP -c $< -o $@
$(FUZZ_DIR)/%.o: %.cpp | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(FUZZ_CXX) $(HOST_CXXFLAGS) $(FUZZ_FLAGS) $(INCLUDES) -MMD -MP -c $< -o $@

# what each harness tests/fuzz/fuzz_NAME.c(pp) links
FUZZ_COMMON := tests/fuzz/fuzz_input.c tests/fuzz/fz_check.c
FUZZ_SRC_link = tests/fuzz/fuzz_link.c tests/fuzz/link_checks.c $(LINK_SRC) $(BUS_SRC)
FUZZ_SRC_slcan = tests/fuzz/fuzz_slcan.c $(SLCAN_SRC)
FUZZ_SRC_canopen = tests/fuzz/fuzz_canopen.c $(CANOPEN_SRC) $(BUS_SRC)
FUZZ_SRC_app = tests/fuzz/fuzz_app.c tests/app/rig_carry.c tests/app/loop_rig.c tools/jointsim/drive.c $(FW_SRC)
FUZZ_SRC_planner = tests/fuzz/fuzz_planner.c $(CORE_SRC) $(ROBOT_C)
FUZZ_SRC_taskfile = tests/fuzz/fuzz_taskfile.cpp $(TASK_SRC) $(CORE_SRC) $(ROBOT_C)
FUZZ_SRC_urdf = tests/fuzz/fuzz_urdf.cpp $(filter-out tools/urdfgen/urdfgen.cpp,$(URDFGEN_SRC))
FUZZ_SRC_gateway_lcm = tests/fuzz/fuzz_gateway_lcm.cpp $(GATEWAY_LIB_SRC)
# the app harness sees every joint command on its way to the bus (fuzz_app.c)
FUZZ_LDFLAGS_app := -Wl,--wrap=ks_to_counts
FUZZ_LDFLAGS_urdf = $(shell pkg-config --libs $(URDFGEN_PKGS) 2>/dev/null)

$(FUZZ_DIR)/tests/fuzz/%.o: INCLUDES += -Itests/fuzz -Itests/app -Itests/common -Itools/jointsim -Ihost/common -Itools/urdfgen \
                                        $(GATEWAY_INCLUDES) -Itests/gateway
$(FUZZ_DIR)/tests/app/%.o: INCLUDES += -Itools/jointsim -Itests/common
$(FUZZ_DIR)/host/common/%.o: INCLUDES += -Ihost/common
$(FUZZ_DIR)/host/common/task_file.o: HOST_CXXFLAGS += -DKS_TASK_DIR='"$(abspath host/tasks)"'
$(FUZZ_DIR)/host/gateway/%.o: INCLUDES += $(GATEWAY_INCLUDES)
$(call objs,fuzz,$(GATEWAY_CORE_SRC) tests/fuzz/fuzz_gateway_lcm.cpp): | $(LCMTYPES_CPP)
$(FUZZ_DIR)/tools/urdfgen/%.o $(FUZZ_DIR)/tests/fuzz/fuzz_urdf.o: HOST_CXXFLAGS += $(shell pkg-config --cflags $(URDFGEN_PKGS) 2>/dev/null)

FUZZ_HARNESSES := link slcan canopen app planner taskfile urdf gateway_lcm
FUZZ_BIN = $(addprefix $(FUZZ_DIR)/bin/fuzz_,$(1))
define fuzz_harness
$(call FUZZ_BIN,$(1)): $$(call objs,fuzz,$$(FUZZ_SRC_$(1)) $$(FUZZ_COMMON))
	@mkdir -p $$(@D)
	$$(FUZZ_CXX) -fsanitize=fuzzer $$(FUZZ_SAN) -o $$@ $$^ $$(FUZZ_LDFLAGS_$(1)) -lm
endef
$(foreach h,$(FUZZ_HARNESSES),$(eval $(call fuzz_harness,$(h))))

# make test: each harness for a bounded time, then the reproducers. A harness with an open finding in
# code another area owns stays out (and so do its reproducers) until that is fixed; none is open.
FUZZ_OPEN :=
FUZZ_TEST := $(filter-out $(FUZZ_OPEN),$(FUZZ_HARNESSES))
FUZZ_TEST_SECONDS ?= 8
FUZZ_TEST_CMDS := $(addprefix $(FUZZ_DIR)/test/fuzz-,$(FUZZ_TEST)) $(FUZZ_DIR)/test/fuzz-regressions

# run-all.sh takes commands without arguments: one small script each, under build/
$(FUZZ_DIR)/test/fuzz-regressions: tests/fuzz/test.mk
	@mkdir -p $(@D)
	@printf '#!/bin/sh\nexec tests/fuzz/replay.sh %s\n' '$(FUZZ_TEST)' >$@ && chmod +x $@
$(FUZZ_DIR)/test/fuzz-%: tests/fuzz/test.mk
	@mkdir -p $(@D)
	@printf '#!/bin/sh\nexec tests/fuzz/run.sh %s %s test\n' $* $(FUZZ_TEST_SECONDS) >$@ && chmod +x $@

export BUILD
TESTS += $(FUZZ_TEST_CMDS)
TEST_DEPS += $(FUZZ_TEST_CMDS) $(call FUZZ_BIN,$(FUZZ_TEST))

FUZZ ?= $(FUZZ_HARNESSES)
FUZZ_SECONDS ?= 60
.PHONY: fuzz test-fuzz
fuzz: $(call FUZZ_BIN,$(FUZZ))
	@rc=0; for h in $(FUZZ); do tests/fuzz/run.sh $$h $(FUZZ_SECONDS) fuzz || rc=1; done; exit $$rc
test-fuzz: $(FUZZ_TEST_CMDS) $(call FUZZ_BIN,$(FUZZ_TEST))
	tests/run-all.sh $(FUZZ_TEST_CMDS)

# make fuzz-seeds: tests/fuzz/corpus/ from the seed logs: the in-memory rig's candump (rig_candump.c)
# and sample LCM messages (tests/lcmtypes/write_log.py); tests/fuzz/seeds.py does the same for a log
# of the real rig (docs/fuzzing.md).
FUZZ_RIG_CANDUMP := $(BUILD)/san/tests/fuzz/rig_candump
FUZZ_VENV_PY := $${KS_VENV:-$$HOME/.cache/kinsync/venv}/bin/python
$(BUILD)/san/tests/fuzz/%.o: INCLUDES += -Itests/app -Itests/common -Itools/jointsim
$(FUZZ_RIG_CANDUMP): $(call objs,san,tests/fuzz/rig_candump.c tests/app/rig_carry.c tests/app/loop_rig.c tools/jointsim/drive.c $(FW_SRC))
	$(CC) -fsanitize=address,undefined -o $@ $^ -lm
.PHONY: fuzz-seeds
fuzz-seeds: $(FUZZ_RIG_CANDUMP) $(LCMTYPES_PY)
	@mkdir -p $(FUZZ_DIR)/seed-logs
	$(FUZZ_RIG_CANDUMP) >$(FUZZ_DIR)/seed-logs/rig.candump
	$(FUZZ_VENV_PY) tests/lcmtypes/write_log.py --types $(LCMTYPES_DIR)/python --out $(FUZZ_DIR)/seed-logs/samples.lcmlog
	$(PYTHON) tests/fuzz/seeds.py --candump $(FUZZ_DIR)/seed-logs/rig.candump --lcmlog $(FUZZ_DIR)/seed-logs/samples.lcmlog \
	  --out tests/fuzz/corpus
