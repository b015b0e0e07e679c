# tests/boards
