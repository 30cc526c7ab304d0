# relayplan::proto and relayplan::api (not yet written)
