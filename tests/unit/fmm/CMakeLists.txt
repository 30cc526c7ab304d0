# tests for fmm
