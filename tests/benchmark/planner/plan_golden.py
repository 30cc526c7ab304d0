#!/usr/bin/env python3
"""Golden of the default scenario's plans: a performance change must not change any plan.

Runs `relayctl plan --local` on the default scenario (embedded map, BS centre, 500 random goals, 50
robots) for seeds 1-3 in both execution modes, AUTO (every strategy's mission time, both modes, from
the runners-up, and the chosen plan) and C1 / S1 alone, and prints one line per mission time (exact:
repr of the double) and a SHA-256 of each returned plan (the whole task graph, schedule and services).

  plan_golden.py RELAYCTL > now.txt            # print
  plan_golden.py RELAYCTL --check GOLDEN.txt   # compare, exit 1 on any difference

The golden file beside this script (plan_golden.txt) was made with main 8a61420, the tree before the
executor's speed-ups of issue 11 (its mission times are also those of f767934, before the relays_used
rename changed the plans' JSON), regenerated on branch evalx for the LS strategy: AUTO lists LS among
its runners-up and picks it in PIPELINED mode (seed 1/2/3: 1800.31 -> 1790.31, 1774.31 -> 1769.74,
1796.80 -> 1795.01 s); every other line is unchanged. Regenerated once more when AUTO in PIPELINED
mode began to run LS in PAPER mode too: three runner-up lines added (LS/PAPER, equal to PAPER AUTO's LS
runner-up), every other line unchanged. Regenerate it only for a change that is meant to change plans.
"""
import argparse
import hashlib
import json
import subprocess
import sys

SEEDS = (1, 2, 3)
MODES = ("pipelined", "paper")
STRATEGIES = ("auto", "C1", "S1")


def run(relayctl, seed, mode, strategy):
    command = [relayctl, "plan", "--local", "--default-map", "--bs", "centre", "--random-goals", "500",
               "--seed", str(seed), "--robots", "50", "--strategy", strategy, "--execution", mode, "--json"]
    out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def lines(relayctl):
    for seed in SEEDS:
        for mode in MODES:
            for strategy in STRATEGIES:
                response = run(relayctl, seed, mode, strategy)
                plan = response["plan"]
                key = f"seed={seed} mode={mode} request={strategy}"
                digest = hashlib.sha256(json.dumps(plan, sort_keys=True).encode()).hexdigest()
                yield (f"{key} chosen={response['chosen_strategy']}/{response['chosen_execution']} "
                       f"mission_time_s={plan['mission_time_s']!r} lower_bound_s={plan.get('lower_bound_s')!r} "
                       f"plan_sha256={digest}")
                for outcome in response.get("runners_up", []):
                    yield (f"{key} runner_up={outcome.get('strategy')}/{outcome.get('execution')} "
                           f"mission_time_s={outcome.get('mission_time_s')!r} error={outcome.get('error', '')!r}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("relayctl")
    parser.add_argument("--check", metavar="GOLDEN")
    args = parser.parse_args()
    now = list(lines(args.relayctl))
    if not args.check:
        print("\n".join(now))
        return 0
    with open(args.check, encoding="utf-8") as f:
        golden = [line.rstrip("\n") for line in f if line.strip()]
    differences = [(a, b) for a, b in zip(golden, now) if a != b]
    if len(golden) != len(now) or differences:
        for a, b in differences[:20]:
            print(f"golden: {a}\nnow:    {b}")
        print(f"{len(differences)} of {len(golden)} lines differ ({len(now)} now)")
        return 1
    print(f"all {len(golden)} lines equal the golden")
    return 0


if __name__ == "__main__":
    sys.exit(main())
