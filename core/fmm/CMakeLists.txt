# relayplan::fmm (not yet written)
