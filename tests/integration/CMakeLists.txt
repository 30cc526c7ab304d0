# integration tests against a real relayplan-server
