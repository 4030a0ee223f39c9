# tools/linksend: host-link test sender for the rig (until the gateway).
LINKSEND_SRC := tools/linksend/linksend.cpp tools/sim/scenarios.cpp $(TASK_SRC) $(ROBOT_C) \
                firmware/port/posix/socketcan.c $(LINK_SRC) $(CORE_SRC)
LINKSEND := $(BUILD)/rel/tools/linksend/kinsync-linksend

$(BUILD)/rel/tools/linksend/%.o: INCLUDES += -Ihost/common -Itools/sim -Ifirmware/port/posix
$(LINKSEND): $(call objs,rel,$(LINKSEND_SRC))
	$(CXX) -o $@ $^ -lm

ALL_TARGETS += $(LINKSEND)
