# tests/lcmrec: kinsync-lcmrec's recording step (CMocka, ASan + UBSan): whatever bytes come are logged as
# they came; a message too big for an LCM log is skipped and counted. (Its options, an unwritable log
# and recording hostile messages through LCM: tests/lcmtypes/test_decode.py.)
LCMREC_TEST := $(BUILD)/san/tests/lcmrec/test_recorder

$(BUILD)/san/tests/lcmrec/%.o: INCLUDES += -Itools/lcmrec
$(LCMREC_TEST): $(LCMREC_TEST).o $(call objs,san,tools/lcmrec/recorder.cpp)
	$(CXX) -fsanitize=address,undefined -o $@ $^ -lcmocka $(LCM_LIBS)

TESTS += $(LCMREC_TEST)
TEST_DEPS += $(LCMREC_TEST)
