# tests for comm
