# tests/sim: the reproduction numbers stay what docs/reproduction.md reports; kinsync-sim's options and outputs.
TESTS += tests/sim/test_reproduction.py tests/sim/test_cli.sh
TEST_DEPS += $(SIM)
