# relayplan-server (not yet written)
