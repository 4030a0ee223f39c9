# tests/taskfile: the task files (host/tasks), their parser, kinsync-taskgen's poses (CMocka, ASan +
# UBSan) and its command line and LCM output (test_taskgen_cli.py). Run from the repo root.
TF_DIR := $(BUILD)/san/tests/taskfile
TF_TESTS := $(TF_DIR)/test_taskfile $(TF_DIR)/test_taskgen
TF_OBJS = $(call objs,san,$(TASKGEN_LIB_SRC))

$(TF_DIR)/%.o: INCLUDES += -Ihost/common -Ihost/taskgen -isystem $(LCMTYPES_DIR)/cpp
$(TF_DIR)/test_taskgen.o: | $(LCMTYPES_CPP)
$(TF_TESTS): $(TF_DIR)/%: $(TF_DIR)/%.o $(TF_OBJS)
	$(CXX) -fsanitize=address,undefined -o $@ $^ -lcmocka -lm

# test_taskgen_cli.py finds kinsync-taskgen and the generated Python types from BUILD
export BUILD
TESTS += $(TF_TESTS) tests/taskfile/test_taskgen_cli.py
TEST_DEPS += $(TF_TESTS) $(TASKGEN) $(LCMTYPES_PY)

.PHONY: test-taskfile
test-taskfile: $(TF_TESTS) $(TASKGEN) $(LCMTYPES_PY)
	tests/run-all.sh $(TF_TESTS) tests/taskfile/test_taskgen_cli.py
