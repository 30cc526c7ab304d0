# tests for order
