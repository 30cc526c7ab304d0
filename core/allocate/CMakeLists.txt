# relayplan::allocate (not yet written)
