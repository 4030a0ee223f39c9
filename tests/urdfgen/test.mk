# tests/urdfgen: urdfgen's error messages and generated tables. The script finds
# $(BUILD)/rel/tools/urdfgen/urdfgen itself from the BUILD environment variable (default build),
# so BUILD is exported to the test commands.
export BUILD
TESTS += tests/urdfgen/test_urdfgen.sh
TEST_DEPS += $(URDFGEN)
