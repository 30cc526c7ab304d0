# tests for relay
