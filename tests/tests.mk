# make test: every test area adds runnable commands to TESTS (and their
# prerequisites to TEST_DEPS) in its own tests/<area>/test.mk.
TESTS :=
TEST_DEPS :=
include $(wildcard tests/*/test.mk)

.PHONY: test
test: $(TEST_DEPS) all
	tests/run-all.sh $(TESTS)
