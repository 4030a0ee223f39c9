# tests/bench: make bench's goals table (tools/bench/goals.py) read from sample tool outputs.
TESTS += tests/bench/test_goals.py
