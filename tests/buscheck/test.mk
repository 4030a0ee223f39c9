# tests/buscheck: kinsync-buscheck (the rig's judge) on hand-made candump logs.
TESTS += tests/buscheck/test_buscheck.py
TEST_DEPS += $(BUSCHECK)
