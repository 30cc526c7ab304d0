# relayplan::relay (not yet written)
