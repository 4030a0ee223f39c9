# tests/posix: kinsync-fw's command line (test_cli.sh finds the binary from the BUILD environment variable).
export BUILD
TESTS += tests/posix/test_cli.sh
TEST_DEPS += $(FW_POSIX)
