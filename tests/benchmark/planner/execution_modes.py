#!/usr/bin/python3
"""PIPELINED vs PAPER AUTO on the paper's grid (issue 11 "Targets").

Runs `relayctl plan --local --json` (AUTO, default PIPELINED execution, which
also executes every strategy in PAPER mode) on the embedded map for each BS,
team, goal count and seed, and prints one line per (BS, goals, robots) with
the mean PAPER-mode AUTO mission, the mean PIPELINED AUTO mission, their mean
ratio and the worst ratio, then the overall mean ratio and how many instances
a larger team made slower. Usage:
  execution_modes.py RELAYCTL [--seeds N] [--out FILE.json]
"""
import argparse
import json
import statistics
import subprocess
import sys


def run(relayctl, bs, goals, robots, seed):
    out = subprocess.run(
        [relayctl, "plan", "--local", "--default-map", "--bs", bs, "--random-goals", str(goals), "--seed",
         str(seed), "--robots", str(robots), "--json", "--quiet"],
        check=True, capture_output=True, text=True).stdout
    response = json.loads(out)
    candidates = [(response["chosen_strategy"], response["chosen_execution"], response["plan"]["mission_time_s"])]
    for outcome in response.get("runners_up", []):
        if outcome.get("ok"):
            candidates.append((outcome["strategy"], outcome["execution"], outcome["mission_time_s"]))
    paper = min(t for _, mode, t in candidates if mode == "EXECUTION_MODE_PAPER")
    return {"bs": bs, "goals": goals, "robots": robots, "seed": seed, "paper_s": paper,
            "auto_s": response["plan"]["mission_time_s"], "strategy": response["chosen_strategy"],
            "execution": response["chosen_execution"]}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("relayctl")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--out")
    args = parser.parse_args()
    rows = []
    for bs in ("centre", "extreme"):
        for goals in (100, 200, 500):
            for robots in (10, 20, 50):
                for seed in range(1, args.seeds + 1):
                    rows.append(run(args.relayctl, bs, goals, robots, seed))
                    print(json.dumps(rows[-1]), file=sys.stderr, flush=True)
    if args.out:
        with open(args.out, "w") as f:
            json.dump(rows, f, indent=1)
    print("| BS | goals | robots | PAPER AUTO mean (s) | PIPELINED AUTO mean (s) | mean ratio | worst ratio |")
    print("|---|---|---|---|---|---|---|")
    for bs in ("centre", "extreme"):
        for goals in (100, 200, 500):
            for robots in (10, 20, 50):
                group = [r for r in rows if (r["bs"], r["goals"], r["robots"]) == (bs, goals, robots)]
                ratios = [r["auto_s"] / r["paper_s"] for r in group]
                print(f"| {bs} | {goals} | {robots} | {statistics.mean(r['paper_s'] for r in group):.0f} | "
                      f"{statistics.mean(r['auto_s'] for r in group):.0f} | {statistics.mean(ratios):.3f} | "
                      f"{max(ratios):.3f} |")
    ratios = [r["auto_s"] / r["paper_s"] for r in rows]
    print(f"\nall {len(rows)} instances: mean ratio {statistics.mean(ratios):.3f}, worst {max(ratios):.3f}, "
          f"mean of means {statistics.mean(r['auto_s'] for r in rows) / statistics.mean(r['paper_s'] for r in rows):.3f}")
    worse = 0
    for r in rows:
        for s in rows:
            if (s["bs"], s["goals"], s["seed"]) == (r["bs"], r["goals"], r["seed"]) and s["robots"] > r["robots"] \
                    and s["auto_s"] > r["auto_s"] + 1e-6:
                worse += 1
    print(f"larger team slower than a smaller one (same BS, goals, seed): {worse} pairs")


if __name__ == "__main__":
    main()
