# client library and relayctl (not yet written)
