# tests/hil: the rig. test_runner.sh checks tools/hil/run's verdicts and timeouts against a fake
# guest (seconds); test_rig.sh boots the real guest once for every scenario of HIL_SCENARIOS plus
# the rig's self-tests (about 35 s with smoke alone). Both find BUILD and HIL_SCENARIOS in the
# environment.
export BUILD HIL_SCENARIOS
TESTS += tests/hil/test_runner.sh tests/hil/test_rig.sh
TEST_DEPS += $(HIL_DEPS)
