# tools/buscheck: judges a rig run from its candump log (kinsync-buscheck), rel variant.
BUSCHECK_SRC := tools/buscheck/buscheck.cpp tools/sim/scenarios.cpp $(TASK_SRC) \
                $(BUS_SRC) $(LINK_SRC) $(CORE_SRC) $(ROBOT_C)
BUSCHECK := $(BUILD)/rel/tools/buscheck/kinsync-buscheck

$(BUILD)/rel/tools/buscheck/%.o: INCLUDES += -Ihost/common -Itools/sim
$(BUSCHECK): $(call objs,rel,$(BUSCHECK_SRC))
	$(CXX) -o $@ $^ -lm

ALL_TARGETS += $(BUSCHECK)
