# host/taskgen: kinsync-taskgen, a task file's object motion on LCM OBJECT_POSES (docs/tasks.md).
# TASKGEN_LIB_SRC is what tests/taskfile links too (san variant); the multicast-route check is the
# gateway's (host/gateway/mcast_route.cpp).
TASKGEN_LIB_SRC := host/taskgen/poses.cpp $(TASK_SRC) $(CORE_SRC) $(ROBOT_C)
TASKGEN := $(BUILD)/rel/host/taskgen/kinsync-taskgen

# the generated LCM C++ headers as system headers: -Werror is for our code
$(BUILD)/rel/host/taskgen/%.o $(BUILD)/san/host/taskgen/%.o: INCLUDES += -Ihost/common -Ihost/gateway -Ifirmware/port/posix -isystem $(LCMTYPES_DIR)/cpp
$(call objs,rel,host/taskgen/main.cpp host/taskgen/poses.cpp) $(call objs,san,host/taskgen/poses.cpp): | $(LCMTYPES_CPP)
$(TASKGEN): $(call objs,rel,host/taskgen/main.cpp host/gateway/mcast_route.cpp host/common/mono_clock.cpp firmware/port/posix/lock_memory.c \
             $(TASKGEN_LIB_SRC))
	$(CXX) -o $@ $^ $(LCM_LIBS) -lm

ALL_TARGETS += $(TASKGEN)
.PHONY: taskgen
taskgen: $(TASKGEN)
