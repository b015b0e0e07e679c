# tests/hal
