# tests/sim: the reproduction numbers stay what docs/reproduction.md reports.
TESTS += tests/sim/test_reproduction.py
TEST_DEPS += $(SIM)
