# relayplan::mission (not yet written)
