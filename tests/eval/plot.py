#!/usr/bin/python3
"""Figures and tables of the evaluation runner's CSV (relayctl eval).

Usage (from the repository top):
  /usr/bin/python3 tests/eval/plot.py RESULTS.csv [MORE.csv ...] --out tests/eval/figures \
      [--auto-timing PLANNED_AUTO.csv]

Writes, for every map in the CSV files:
  fig5_<map>_<execution>.png  mean mission time per strategy like the paper's
                              Fig. 5: rows BS (extreme, centre, ...), columns
                              goals, one line per team size (mean over seeds)
  served_<map>.png            share of goals served per team size (the paper
                              reports 50 % / 90 % with 5 robots)
and summary.md: Table 2 (computation times), strategy ranks, concurrent vs
sequential, LS against the best of the 17, AUTO's gain over C1, S1 and LS,
mission / lower bound, relays per goal, PIPELINED over PAPER when both modes
are present.

LS (the local search strategy) is drawn and tabled where the CSV has LS rows;
files without them (older runs) give the figures and tables they gave before.
An AUTO row whose stages column reads "derived=<n>" was not planned: the
runner made it from the n rows of the plans AUTO compares (client/eval_runner.h),
so its execute_ms / total_ms are sums over those rows; Table 2 says which kind
of AUTO row each AUTO column reads. --auto-timing adds a column of planned
AUTO calls measured apart (their mission times are not read).

Needs Debian's python3-matplotlib (docker/install-deps.sh test). Rows whose
status is not OK or whose plan failed validation are counted and left out.
"""
import argparse
import collections
import csv
import os
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

STRATEGIES = [f"S{i}" for i in range(1, 9)] + [f"C{i}" for i in range(1, 10)]
SEQUENTIAL = STRATEGIES[:8]
CONCURRENT = STRATEGIES[8:]
LS = "LS"
BS_ORDER = {"extreme": 0, "centre": 1}
# The paper's Table 2 (seconds) and its served shares with 5 robots.
PAPER_RELAY = {100: 1.72, 200: 2.67, 500: 5.67}
PAPER_ALLOCATION = {100: [0.23, 0.62, 0.8, 1.52], 200: [0.4, 1.01, 1.28, 2.23], 500: [0.96, 2.14, 2.6, 4.1]}
PAPER_SERVED_5 = {"extreme": 50.0, "centre": 90.0}


def read_rows(paths):
    rows, bad = [], 0
    for path in paths:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                if row["status"] != "OK" or row["valid"] != "yes":
                    bad += 1
                    continue
                # relay_posts_filled was named relays_used in files written before 2026-12-22.
                if "relay_posts_filled" not in row:
                    row["relay_posts_filled"] = row.pop("relays_used")
                for key in ("robots", "goals", "seed", "goals_served", "clusters", "tree_relays",
                            "relay_posts_filled"):
                    row[key] = int(row[key])
                for key in ("mission_time_s", "lower_bound_s", "goals_served_pct", "relay_tree_ms",
                            "cluster_costs_ms", "execute_ms", "total_ms"):
                    row[key] = float(row[key])
                rows.append(row)
    return rows, bad


def auto_timing_rows(paths):
    """The planned AUTO rows of `paths` (derived ones carry no AUTO timing)."""
    rows, _ = read_rows(paths) if paths else ([], 0)
    return [r for r in rows if r["strategy"] == "AUTO" and derived_count(r) is None]


def mean(values):
    return statistics.fmean(values) if values else float("nan")


def derived_count(row):
    """n of an AUTO row made by the runner from n other rows (stages "derived=<n>"), else None."""
    stages = row.get("stages", "")
    if not stages.startswith("derived="):
        return None
    return int(stages[len("derived="):].split(";")[0])


def plotted_strategies(rows):
    """The Fig. 5 x axis: the 17, LS when the rows have it, AUTO."""
    return STRATEGIES + ([LS] if any(r["strategy"] == LS for r in rows) else []) + ["AUTO"]


def cell_means(rows):
    """(map, execution, bs, robots, goals) -> strategy -> mean mission time over seeds."""
    times = collections.defaultdict(lambda: collections.defaultdict(list))
    for r in rows:
        times[(r["map"], r["execution"], r["bs"], r["robots"], r["goals"])][r["strategy"]].append(r["mission_time_s"])
    return {cell: {s: mean(v) for s, v in by.items()} for cell, by in times.items()}


def sorted_bs(values):
    return sorted(values, key=lambda b: (BS_ORDER.get(b, 9), b))


def plot_fig5(rows, means, out_dir):
    written = []
    for (map_name, execution) in sorted({(r["map"], r["execution"]) for r in rows}):
        sub = [r for r in rows if r["map"] == map_name and r["execution"] == execution]
        bss = sorted_bs({r["bs"] for r in sub})
        goals = sorted({r["goals"] for r in sub})
        robots = sorted({r["robots"] for r in sub})
        seeds = len({r["seed"] for r in sub})
        fig, axes = plt.subplots(len(bss), len(goals), figsize=(4.2 * len(goals), 3.0 * len(bss)), squeeze=False,
                                 sharex=True)
        names = plotted_strategies(sub)
        x = list(range(len(names)))
        for i, bs in enumerate(bss):
            for j, g in enumerate(goals):
                ax = axes[i][j]
                for n in robots:
                    cell = means.get((map_name, execution, bs, n, g), {})
                    y = [cell.get(s, float("nan")) / 3600.0 for s in names]
                    served = mean([r["goals_served_pct"] for r in sub
                                   if r["bs"] == bs and r["goals"] == g and r["robots"] == n])
                    full = served >= 99.999
                    label = f"{n} robots" + ("" if full else f" ({served:.0f} % served)")
                    ax.plot(x, y, marker="o", markersize=3, linewidth=1.2, linestyle="-" if full else ":",
                            label=label)
                ax.set_title(f"BS {bs}, {g} goals", fontsize=9)
                ax.axvline(7.5, color="grey", linewidth=0.5)
                ax.axvline(16.5, color="grey", linewidth=0.5)
                ax.grid(True, linewidth=0.3)
                ax.tick_params(labelsize=7)
                if j == 0:
                    ax.set_ylabel("mission time (h)", fontsize=8)
                ax.legend(fontsize=6, loc="upper left")
                ax.set_xticks(x)
                ax.set_xticklabels(names, rotation=90, fontsize=7)
        fig.suptitle(f"{map_name}: mean mission time over {seeds} seeds, {execution} execution "
                     f"(dotted: not every goal served)", fontsize=10)
        fig.tight_layout()
        path = os.path.join(out_dir, f"fig5_{map_name}_{execution}.png")
        fig.savefig(path, dpi=72)
        plt.close(fig)
        written.append(path)
    return written


def plot_served(rows, out_dir):
    written = []
    for map_name in sorted({r["map"] for r in rows}):
        sub = [r for r in rows if r["map"] == map_name and r["strategy"] == "AUTO"]
        bss = sorted_bs({r["bs"] for r in sub})
        goals = sorted({r["goals"] for r in sub})
        robots = sorted({r["robots"] for r in sub})
        fig, axes = plt.subplots(1, len(bss), figsize=(4.5 * len(bss), 3.2), squeeze=False, sharey=True)
        for i, bs in enumerate(bss):
            ax = axes[0][i]
            for n in robots:
                y = [mean([r["goals_served_pct"] for r in sub if r["bs"] == bs and r["goals"] == g and r["robots"] == n])
                     for g in goals]
                ax.plot(goals, y, marker="o", label=f"{n} robots")
            bound = [mean([100.0 * int(r["hop_bound_served"]) / r["goals"] for r in sub
                           if r["bs"] == bs and r["goals"] == g and r["robots"] == min(robots)
                           and r.get("hop_bound_served", "") != ""]) for g in goals]
            if all(b == b for b in bound):  # not NaN: the hop bound was computed
                ax.plot(goals, bound, color="grey", linestyle=":", marker="x",
                        label=f"hop bound, {min(robots)} robots (no plan serves more)")
            if map_name == "office" and bs in PAPER_SERVED_5:
                ax.axhline(PAPER_SERVED_5[bs], color="black", linestyle="--", linewidth=0.8,
                           label=f"paper, 5 robots ({PAPER_SERVED_5[bs]:.0f} %)")
            ax.set_title(f"{map_name}, BS {bs}", fontsize=9)
            ax.set_xlabel("goals", fontsize=8)
            ax.set_xticks(goals)
            ax.set_ylim(0, 105)
            ax.grid(True, linewidth=0.3)
            if i == 0:
                ax.set_ylabel("goals served (%)", fontsize=8)
            ax.legend(fontsize=7, loc="lower right")
        fig.tight_layout()
        path = os.path.join(out_dir, f"served_{map_name}.png")
        fig.savefig(path, dpi=72)
        plt.close(fig)
        written.append(path)
    return written


def ranks(means, map_name, execution, min_robots, names=STRATEGIES):
    """Mean rank (1 = best) of each strategy of `names` over the (bs, robots, goals) cells."""
    total = collections.defaultdict(list)
    for (m, e, bs, n, g), cell in means.items():
        if m != map_name or e != execution or n < min_robots:
            continue
        ordered = sorted((cell[s], s) for s in names if s in cell)
        for rank, (_, s) in enumerate(ordered, 1):
            total[s].append(rank)
    return sorted(((mean(v), s) for s, v in total.items()))


def ls_table(by_instance, robots):
    """LS against the best of the 17 per instance, one line per team size (markdown lines)."""
    out = ["LS against the best of the 17 on each instance (gain > 0: LS is shorter than every one of the 17; "
           "means over BS, goals and seeds; AUTO, which also runs LS, for comparison):\n",
           "| robots | LS gain over the best of the 17 | instances where LS is shorter | "
           "LS gain over the best sequential | AUTO gain over the best of the 17 |",
           "|---|---|---|---|---|"]
    for n in robots:
        ls_gain, seq_gain, auto_gain, shorter = [], [], [], 0
        for (bs, n_robots, g, seed), runs in sorted(by_instance.items()):
            if n_robots != n or LS not in runs or not all(s in runs for s in STRATEGIES):
                continue
            best = min(runs[s]["mission_time_s"] for s in STRATEGIES)
            best_seq = min(runs[s]["mission_time_s"] for s in SEQUENTIAL)
            ls = runs[LS]["mission_time_s"]
            if best <= 0 or best_seq <= 0:
                continue
            ls_gain.append(100.0 * (best - ls) / best)
            seq_gain.append(100.0 * (best_seq - ls) / best_seq)
            shorter += ls < best
            if "AUTO" in runs:
                auto_gain.append(100.0 * (best - runs["AUTO"]["mission_time_s"]) / best)
        if ls_gain:
            auto = f"{mean(auto_gain):+.1f} %" if auto_gain else ""
            out.append(f"| {n} | {mean(ls_gain):+.1f} % | {shorter} of {len(ls_gain)} | {mean(seq_gain):+.1f} % | "
                       f"{auto} |")
    out.append("")
    return out


def table2(map_name, sub, goals, robots, timing=()):
    """Table 2 (computation times) of one map and execution mode (markdown lines).

    The AUTO columns say which AUTO rows they read: planned rows are a measured
    PlanDeployment call; derived rows (stages "derived=<n>") are sums over the
    rows of the n plans AUTO compares, not a measured AUTO run. `timing`:
    planned AUTO rows measured apart from `sub` (plot.py --auto-timing).
    """
    largest = robots[-1]

    def seconds(r):
        return (r["cluster_costs_ms"] + r["execute_ms"]) / 1000.0

    autos = [r for r in sub if r["strategy"] == "AUTO" and r["robots"] == largest]
    planned = any(derived_count(r) is None for r in autos)
    counts = sorted({derived_count(r) for r in autos if derived_count(r) is not None})
    timing = [r for r in timing if r["robots"] == largest]
    # The columns after the allocations: (title, rows, which of them of the largest team they average).
    extra = []
    if any(r["strategy"] == LS for r in sub):
        extra.append((f"LS, {largest} robots", sub, lambda r: r["strategy"] == LS))
    if planned:
        extra.append((f"AUTO, {largest} robots, planned", sub,
                      lambda r: r["strategy"] == "AUTO" and derived_count(r) is None))
    if counts:
        extra.append((f"AUTO, {largest} robots, derived: sum of the plans AUTO compares¹", sub,
                      lambda r: r["strategy"] == "AUTO" and derived_count(r) is not None))
    if timing:
        extra.append((f"AUTO, {largest} robots, planned, measured apart²", timing, lambda r: True))
    header = ("| goals | relay tree | " + " | ".join(f"allocation, {n} robots" for n in robots) + " |"
              + "".join(f" {title} |" for title, _, _ in extra))
    out = ["Table 2, computation times (seconds; relay tree and allocation are means over seeds and the rows "
           "of S1…C9, LS and AUTO apart; allocation = cluster costs + order + execution of one strategy; the "
           "field cache is shared by the whole run, so fields are mostly warm; paper in brackets):\n",
           header, "|---|---|" + "---|" * (header.count("|") - 3)]
    for g in goals:
        relay = mean([r["relay_tree_ms"] / 1000.0 for r in sub if r["goals"] == g and r["strategy"] in STRATEGIES])
        line = f"| {g} | {relay:.3f}" + (f" ({PAPER_RELAY[g]})" if map_name == "office" and g in PAPER_RELAY
                                         else "") + " |"
        for n in robots:
            alloc = mean([seconds(r) for r in sub if r["goals"] == g and r["robots"] == n
                          and r["strategy"] in STRATEGIES])
            paper = ""
            if map_name == "office" and g in PAPER_ALLOCATION and n in (5, 10, 20, 50):
                paper = f" ({PAPER_ALLOCATION[g][(5, 10, 20, 50).index(n)]})"
            line += f" {alloc:.3f}{paper} |"
        for _, source, keep in extra:
            sel = [seconds(r) for r in source if r["goals"] == g and r["robots"] == largest and keep(r)]
            line += f" {mean(sel):.3f} |" if sel else " |"
        out.append(line)
    if counts:
        n_text = str(counts[0]) if len(counts) == 1 else f"{counts[0]}–{counts[-1]}"
        out.append(f"\n¹ Not a measured AUTO run, and not what an AUTO call costs. These AUTO rows were derived by "
                   f"the runner (stages \"derived=<n>\", n = {n_text} here) from the rows of the n plans AUTO "
                   f"compares (which ones: DeriveAutoRow in client/eval_runner.cc): the figure is one strategy's "
                   f"cluster costs plus the sum of the n plans' order + execution times, each measured in its own "
                   f"call of the grid (a smaller team's AUTO row counts with its own sum). A planned AUTO call "
                   f"(relayctl eval --replan-auto) shares the relay tree and the cluster costs"
                   + (" and takes another time (²)." if timing else " and takes another time."))
    if timing:
        seeds = sorted({r["seed"] for r in timing})
        out.append(f"\n² Planned AUTO calls (relayctl eval --replan-auto) measured apart from this grid "
                   f"(plot.py --auto-timing), {len(timing)} calls, seeds {', '.join(map(str, seeds))}: "
                   f"cluster costs + AUTO's execution, mean over seeds.")
    out.append("")
    return out


def summary(rows, means, bad, timing=()):
    out = []
    out.append(f"Rows used: {len(rows)} (left out, not OK or not valid: {bad}).\n")
    for map_name in sorted({r["map"] for r in rows}):
        for execution in sorted({r["execution"] for r in rows if r["map"] == map_name}):
            sub = [r for r in rows if r["map"] == map_name and r["execution"] == execution]
            bss = sorted_bs({r["bs"] for r in sub})
            goals = sorted({r["goals"] for r in sub})
            robots = sorted({r["robots"] for r in sub})
            seeds = sorted({r["seed"] for r in sub})
            out.append(f"## {map_name}, {execution} execution ({len(seeds)} seeds)\n")

            out.append("Goals served (%, mean over seeds; the same for every strategy):\n")
            out.append("| BS | goals | " + " | ".join(f"{n} robots" for n in robots) + " |")
            out.append("|---|---|" + "---|" * len(robots))
            for bs in bss:
                for g in goals:
                    vals = [mean([r["goals_served_pct"] for r in sub if r["strategy"] == "AUTO" and r["bs"] == bs
                                  and r["goals"] == g and r["robots"] == n]) for n in robots]
                    out.append(f"| {bs} | {g} | " + " | ".join(f"{v:.1f}" for v in vals) + " |")
            out.append("")

            with_hops = [r for r in sub if r["strategy"] == "AUTO" and r.get("hop_bound_served", "") != ""]
            if with_hops:
                out.append("Served against the hop bound (AUTO rows, means over seeds): the bound is the share of "
                           "goals g with hops(g) <= robots, which no plan exceeds; hops are the fewest "
                           "line-of-sight hops from the BS (LineOfSightHops); 'asked' is the mean relays_required "
                           "+ 1 of the served goals' clusters:\n")
                out.append("| BS | robots | goals | served % | hop bound % | hops of served goals | robots asked |")
                out.append("|---|---|---|---|---|---|---|")
                for bs in bss:
                    for n in robots:
                        for g in goals:
                            sel = [r for r in with_hops if r["bs"] == bs and r["goals"] == g and r["robots"] == n]
                            if not sel:
                                continue
                            out.append(
                                f"| {bs} | {n} | {g} | {mean([r['goals_served_pct'] for r in sel]):.1f} | "
                                f"{mean([100.0 * int(r['hop_bound_served']) / r['goals'] for r in sel]):.1f} | "
                                f"{mean([float(r['served_goal_hops_mean']) for r in sel]):.2f} | "
                                f"{mean([float(r['served_goal_robots_mean']) for r in sel]):.2f} |")
                out.append("")

            out.append("Relay tree (AUTO rows, mean over seeds): clusters, relay robots the kept clusters need "
                       "per served goal, and the largest cluster's need:\n")
            out.append("| BS | robots | goals | clusters | relays / served goal | largest cluster (robots) |")
            out.append("|---|---|---|---|---|---|")
            for bs in bss:
                for n in robots:
                    for g in goals:
                        sel = [r for r in sub if r["strategy"] == "AUTO" and r["bs"] == bs and r["goals"] == g
                               and r["robots"] == n]
                        if not sel:
                            continue
                        out.append(f"| {bs} | {n} | {g} | {mean([r['clusters'] for r in sel]):.1f} | "
                                   f"{mean([r['tree_relays'] / max(1, r['goals_served']) for r in sel]):.3f} | "
                                   f"{mean([int(r['max_cluster_relays']) for r in sel]):.1f} |")
            out.append("")

            for min_robots, what in ((min(robots), "every team size"), (10, "10 robots and more")):
                ordered = ranks(means, map_name, execution, min_robots)
                if not ordered:
                    continue
                out.append(f"Mean rank of each strategy over the (BS, robots, goals) cells, {what} "
                           f"(1 = shortest mean mission):\n")
                out.append("| " + " | ".join(s for _, s in ordered) + " |")
                out.append("|" + "---|" * len(ordered))
                out.append("| " + " | ".join(f"{v:.1f}" for v, _ in ordered) + " |")
                position = {s: i + 1 for i, (_, s) in enumerate(ordered)}
                if "C1" in position:
                    out.append(f"\nC1 is {position['C1']} of {len(ordered)}.")
                with_ls = ranks(means, map_name, execution, min_robots, STRATEGIES + [LS])
                ls_rank = [(i + 1, v) for i, (v, s) in enumerate(with_ls) if s == LS]
                if ls_rank:
                    out.append(f"\nRanked with the 17 (the row above is without it), LS is {ls_rank[0][0]} of "
                               f"{len(with_ls)} (mean rank {ls_rank[0][1]:.1f}).")
                out.append("")

            has_ls = any(r["strategy"] == LS for r in sub)
            out.append("Best concurrent against best sequential (means over seeds; gain > 0: concurrent "
                       "is faster" + ("; LS's gain is over the better of the two" if has_ls else "") + "):\n")
            out.append("| BS | robots | goals | best sequential | best concurrent | gain |"
                       + (" LS | LS gain |" if has_ls else ""))
            out.append("|---|---|---|---|---|---|" + ("---|---|" if has_ls else ""))
            for bs in bss:
                for n in robots:
                    for g in goals:
                        cell = means.get((map_name, execution, bs, n, g), {})
                        if not any(s in cell for s in SEQUENTIAL) or not any(s in cell for s in CONCURRENT):
                            continue
                        seq = min((cell[s], s) for s in SEQUENTIAL if s in cell)
                        con = min((cell[s], s) for s in CONCURRENT if s in cell)
                        line = (f"| {bs} | {n} | {g} | {seq[1]} {seq[0]:.0f} s | {con[1]} {con[0]:.0f} s | "
                                f"{100.0 * (seq[0] - con[0]) / seq[0]:+.1f} % |")
                        if has_ls:
                            best = min(seq[0], con[0])
                            line += (f" {cell[LS]:.0f} s | {100.0 * (best - cell[LS]) / best:+.1f} % |" if LS in cell
                                     else " | |")
                        out.append(line)
            out.append("")

            out.append("LC against MC on the same cluster graph (mean over the cells with 10 robots and more of "
                       "(LC - MC) / LC; > 0: MC is faster):\n")
            for lc, mc, graph in (("C1", "C2", "RL"), ("C4", "C5", "DL"), ("C7", "C8", "RDL")):
                diffs = [100.0 * (cell[lc] - cell[mc]) / cell[lc] for (m, e, bs, n, g), cell in means.items()
                         if m == map_name and e == execution and n >= 10 and lc in cell and mc in cell]
                if diffs:
                    wins = sum(1 for d in diffs if d > 0)
                    out.append(f"- {graph}: {lc} vs {mc}: {mean(diffs):+.1f} % (MC faster in {wins} of "
                               f"{len(diffs)} cells)")
            out.append("")

            by_instance = collections.defaultdict(dict)
            for r in sub:
                by_instance[(r["bs"], r["robots"], r["goals"], r["seed"])][r["strategy"]] = r
            gains = collections.defaultdict(list)
            ratio = []
            chosen = collections.Counter()
            for runs in by_instance.values():
                if "AUTO" not in runs:
                    continue
                a = runs["AUTO"]
                chosen[a["chosen"]] += 1
                if a["lower_bound_s"] > 0:
                    ratio.append(a["mission_time_s"] / a["lower_bound_s"])
                for s in ("C1", "S1", LS):
                    if s in runs and runs[s]["mission_time_s"] > 0:
                        gains[s].append(100.0 * (runs[s]["mission_time_s"] - a["mission_time_s"])
                                        / runs[s]["mission_time_s"])
            for s in ("C1", "S1", LS):
                if gains[s]:
                    out.append(f"AUTO's mean gain over {s}: {mean(gains[s]):.1f} % "
                               f"(median {statistics.median(gains[s]):.1f} %, {len(gains[s])} instances).")
            if ratio:
                out.append(f"Mission / lower bound (AUTO): mean {mean(ratio):.2f}, median "
                           f"{statistics.median(ratio):.2f}, min {min(ratio):.2f}, max {max(ratio):.2f}.")
            if chosen:
                out.append("AUTO's picks: " + ", ".join(f"{s} {c}" for s, c in chosen.most_common()) + ".")
            out.append("")

            if has_ls:
                out.extend(ls_table(by_instance, robots))

            out.extend(table2(map_name, sub, goals, robots,
                              [r for r in timing if r["map"] == map_name and r["execution"] == execution]))

    executions = sorted({r["execution"] for r in rows})

    if "paper" in executions and "pipelined" in executions:
        keyed = {(r["map"], r["bs"], r["robots"], r["goals"], r["seed"], r["strategy"], r["execution"]): r
                 for r in rows}
        gains = collections.defaultdict(list)
        for (m, bs, n, g, seed, s, e), r in keyed.items():
            if e != "paper":
                continue
            other = keyed.get((m, bs, n, g, seed, s, "pipelined"))
            if other and r["mission_time_s"] > 0:
                kind = s if s in ("AUTO", LS) else "single strategies (S1…C9)"
                gains[(m, kind)].append(100.0 * (r["mission_time_s"] - other["mission_time_s"]) / r["mission_time_s"])
        out.append("## PIPELINED over PAPER\n")
        kinds = ["single strategies (S1…C9)", LS, "AUTO"]
        for (m, kind), v in sorted(gains.items(), key=lambda item: (item[0][0], kinds.index(item[0][1]))):
            out.append(f"{m}, {kind}: mean gain {mean(v):.1f} % "
                       f"(median {statistics.median(v):.1f} %, {len(v)} pairs).")
        out.append("")
    return "\n".join(out) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("csv", nargs="+", help="CSV files written by relayctl eval")
    parser.add_argument("--out", required=True, help="folder for the PNG files and summary.md")
    parser.add_argument("--auto-timing", action="append", default=[], metavar="CSV",
                        help="CSV of planned AUTO rows (relayctl eval --strategies auto --replan-auto) whose "
                             "times fill a measured AUTO column of Table 2; nothing else is read from it")
    args = parser.parse_args()
    rows, bad = read_rows(args.csv)
    if not rows:
        print("plot.py: no usable rows", file=sys.stderr)
        return 2
    os.makedirs(args.out, exist_ok=True)
    means = cell_means(rows)
    written = plot_fig5(rows, means, args.out) + plot_served(rows, args.out)
    path = os.path.join(args.out, "summary.md")
    with open(path, "w") as f:
        f.write(summary(rows, means, bad, auto_timing_rows(args.auto_timing)))
    written.append(path)
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
