# tests for allocate
