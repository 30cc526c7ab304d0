#!/usr/bin/python3
"""Plan the default scenario through relayplan-server with the Python client.

usage: plan_office.py [HOST:PORT]        (pip install client/python first)
"""
import os
import sys

import relayplan

HERE = os.path.dirname(os.path.abspath(__file__))
target = sys.argv[1] if len(sys.argv) > 1 else "127.0.0.1:50051"
goals = relayplan.read_points_csv(os.path.join(HERE, "..", "data", "office_goals.csv"))
with relayplan.Client(target, deadline_s=60) as client:
    try:
        response = client.plan(os.path.join(HERE, "..", "maps", "office.yaml"), base_station=(22.9, 32.9),
                               goals=goals, robots=20, strategy="auto")
    except relayplan.InvalidArgumentError as error:
        sys.exit(f"bad request: {error.fields}")
plan = response.plan
print(f"strategy {relayplan.strategy_short_name(response.chosen_strategy)}: mission {plan.mission_time_s:.1f} s, "
      f"{len(plan.services)} goals served, {len(plan.unserved)} unserved, "
      f"{plan.relays_used} robots stood as relays on {plan.relay_posts_filled} relay posts")
