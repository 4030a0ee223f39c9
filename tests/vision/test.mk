# tests/vision: kinsync-vision (CMocka, ASan + UBSan): the calibration file, image headers read
# before decoding, the synthetic camera's
# real-time pacing, the synthetic camera and
# the marker detector's accuracy on a fixed sequence against the true poses, the pose gate, the
# colour detector, calibration from rendered boards; and the command line's bad-input cases and a
# run on LCM (test_cli.py, on the rel binary).
VISION_TEST_DIR := $(BUILD)/san/tests/vision
VISION_TESTS := test_camera test_images test_source test_accuracy test_pose_gate test_pose_filter test_calibrate test_colour
VISION_TEST_BINS := $(addprefix $(VISION_TEST_DIR)/,$(VISION_TESTS))

$(VISION_TEST_DIR)/%.o: INCLUDES += $(VISION_INCLUDES) -Itests/vision
$(addsuffix .o,$(VISION_TEST_BINS)): | $(LCMTYPES_CPP)
$(VISION_TEST_BINS): $(VISION_TEST_DIR)/%: $(VISION_TEST_DIR)/%.o $(call objs,san,$(VISION_LIB_SRC))
	$(CXX) -fsanitize=address,undefined -o $@ $^ $(OPENCV_LIBS) -lcmocka -lm

export BUILD
TESTS += $(VISION_TEST_BINS) tests/vision/test_cli.py
TEST_DEPS += $(VISION_TEST_BINS) $(VISION) $(LCMTYPES_PY)

.PHONY: test-vision
test-vision: $(VISION_TEST_BINS) $(VISION) $(LCMTYPES_PY)
	tests/run-all.sh $(VISION_TEST_BINS) tests/vision/test_cli.py
