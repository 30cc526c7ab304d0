# relayplan::planner (not yet written)
