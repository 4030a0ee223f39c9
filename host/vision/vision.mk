# host/vision: kinsync-vision, object poses from a camera on LCM OBJECT_POSES (docs/vision.md).
# VISION_CORE_SRC is everything but main and its --show check (tests/vision and the vision bench link it).
VISION_MAIN_SRC := host/vision/main.cpp host/vision/display.cpp
VISION_CORE_SRC := $(filter-out $(VISION_MAIN_SRC),$(wildcard host/vision/*.cpp)) host/taskgen/poses.cpp host/common/mono_clock.cpp
VISION_LIB_SRC = $(VISION_CORE_SRC) $(TASK_SRC) $(CORE_SRC) $(ROBOT_C)
VISION := $(BUILD)/rel/host/vision/kinsync-vision
# OpenCV (Debian's, with contrib for ArUco) and the LCM types as system headers: -Werror is for our code
OPENCV_CFLAGS := -isystem /usr/include/opencv4
OPENCV_LIBS := -lopencv_aruco -lopencv_calib3d -lopencv_highgui -lopencv_videoio -lopencv_imgcodecs -lopencv_imgproc -lopencv_core
VISION_INCLUDES := -Ihost/vision -Ihost/common -Ihost/taskgen -Ihost/gateway -isystem $(LCMTYPES_DIR)/cpp $(OPENCV_CFLAGS)

$(BUILD)/rel/host/vision/%.o $(BUILD)/san/host/vision/%.o: INCLUDES += $(VISION_INCLUDES)
$(call objs,rel,$(VISION_CORE_SRC) $(VISION_MAIN_SRC)) $(call objs,san,$(VISION_CORE_SRC)): | $(LCMTYPES_CPP)
$(VISION): $(call objs,rel,$(VISION_MAIN_SRC) host/gateway/mcast_route.cpp $(VISION_LIB_SRC))
	$(CXX) -o $@ $^ $(OPENCV_LIBS) $(LCM_LIBS) -lxcb -lm

ALL_TARGETS += $(VISION)
.PHONY: vision
vision: $(VISION)
# the synthetic camera's calibration file, found from wherever the binary runs
$(BUILD)/rel/host/vision/options.o $(BUILD)/san/host/vision/options.o: HOST_CXXFLAGS += -DKS_VISION_DIR='"$(abspath host/vision)"'
# the rig: vision in the loop (tests/hil/vision_common.sh)
HIL_SCENARIOS += vision_carry vision_dropout
HIL_DEPS += $(VISION)
