# tests/unit: CMocka unit tests of the float core against independent double-precision truth
# (Orocos KDL, finite differences, Rodrigues, Eigen). ASan + UBSan variant; run from the repo root.
UNIT_DIR := $(BUILD)/san/tests/unit
UNIT_CORE_OBJS = $(call objs,san,$(CORE_SRC) $(ROBOT_C))
UNIT_LDFLAGS := -fsanitize=address,undefined

# KDL / urdfdom headers (tools/kdlref/kdlref.mk); their -I dirs are /usr/include and
# /usr/include/eigen3, which GCC keeps as system dirs, so -Werror does not apply to those headers
$(UNIT_DIR)/test_kdl.o: HOST_CXXFLAGS += $(KDLREF_CFLAGS)

$(UNIT_DIR)/test_kdl: $(UNIT_DIR)/test_kdl.o $(call objs,san,$(KDLREF_SRC)) $(UNIT_CORE_OBJS)
	$(CXX) $(UNIT_LDFLAGS) $^ -o $@ $(KDLREF_LIBS) -lcmocka -lm

# test_dls: the planner's systems of tools/dlsstudy (they read the shipped scenarios and task files)
$(UNIT_DIR)/test_dls.o: INCLUDES += -Itools/dlsstudy
$(UNIT_DIR)/test_dls: $(UNIT_DIR)/test_dls.o $(call objs,san,$(DLS_SYSTEMS_SRC)) $(UNIT_CORE_OBJS)
	$(CXX) $(UNIT_LDFLAGS) $^ -o $@ -lcmocka -lm

$(UNIT_DIR)/test_fd $(UNIT_DIR)/test_rotation $(UNIT_DIR)/test_kin_gen $(UNIT_DIR)/test_sincos: $(UNIT_DIR)/%: $(UNIT_DIR)/%.o $(UNIT_CORE_OBJS)
	$(CC) $(UNIT_LDFLAGS) $^ -o $@ -lcmocka -lm

UNIT_TESTS := $(addprefix $(UNIT_DIR)/,test_kdl test_fd test_rotation test_dls test_kin_gen test_sincos)
TESTS += $(UNIT_TESTS)
TEST_DEPS += $(UNIT_TESTS)

.PHONY: test-unit
test-unit: $(UNIT_TESTS)
	tests/run-all.sh $(UNIT_TESTS)
