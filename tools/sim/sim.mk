# tools/sim: the in-process simulator (kinsync-sim) on the planner core.
SIM_SRC := $(wildcard tools/sim/*.cpp) host/common/task_motion.cpp
SIM := $(BUILD)/rel/tools/sim/kinsync-sim
CORE_LIB_SRC = $(CORE_SRC) $(ROBOT_C)

$(BUILD)/rel/tools/sim/%.o $(BUILD)/rel/host/common/%.o: INCLUDES += -Ihost/common
$(SIM): $(call objs,rel,$(SIM_SRC)) $(call objs,rel,$(CORE_LIB_SRC))
	$(CXX) -o $@ $^ -lm

ALL_TARGETS += $(SIM)
.PHONY: sim
sim: $(SIM)
	$(SIM) --out $(BUILD)/sim
