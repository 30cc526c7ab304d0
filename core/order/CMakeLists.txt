# relayplan::order (not yet written)
