# relayplan::comm (not yet written)
