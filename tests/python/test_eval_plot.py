"""tests/eval/plot.py on small hand-made CSV files: the tables it writes, with
LS rows, derived AUTO rows (Table 2's note) and a legacy file without LS."""
import csv
import importlib.util
import os
import subprocess
import sys

import pytest

SOURCE_DIR = os.environ.get("RELAYPLAN_SOURCE_DIR",
                            os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
PLOT = os.path.join(SOURCE_DIR, "tests", "eval", "plot.py")

# client/eval_runner.h's columns; LEGACY_HEADER names relay_posts_filled relays_used.
HEADER = ("map,bs,robots,goals,seed,strategy,execution,bs_x,bs_y,chosen,status,mission_time_s,lower_bound_s,"
          "goals_served,goals_served_pct,unserved_team_too_small,clusters,tree_relays,max_cluster_relays,"
          "goals_at_bs,hop_bound_served,served_goal_hops_mean,served_goal_robots_mean,relay_posts_filled,"
          "total_distance_m,valid,relay_tree_ms,cluster_costs_ms,execute_ms,validate_ms,total_ms,stages,"
          "error").split(",")
LEGACY_HEADER = [("relays_used" if c == "relay_posts_filled" else c) for c in HEADER]
STRATEGIES = [f"S{i}" for i in range(1, 9)] + [f"C{i}" for i in range(1, 10)]
ROBOTS = (5, 10)
SEEDS = (1, 2)


def row(robots, seed, strategy, execution, mission, execute_ms, stages, chosen=None):
    return {"map": "toy", "bs": "centre", "robots": robots, "goals": 10, "seed": seed, "strategy": strategy,
            "execution": execution, "bs_x": "1.000", "bs_y": "1.000", "chosen": chosen or strategy, "status": "OK",
            "mission_time_s": f"{mission:.3f}", "lower_bound_s": "100.000", "goals_served": 10,
            "goals_served_pct": "100.00", "unserved_team_too_small": 0, "clusters": 3, "tree_relays": 4,
            "max_cluster_relays": 2, "goals_at_bs": 1, "hop_bound_served": 10, "served_goal_hops_mean": "2.000",
            "served_goal_robots_mean": "3.000", "relay_posts_filled": 4, "total_distance_m": "50.000",
            "valid": "yes", "relay_tree_ms": "5.00", "cluster_costs_ms": "10.00", "execute_ms": f"{execute_ms:.2f}",
            "validate_ms": "1.00", "total_ms": f"{execute_ms + 15:.2f}", "stages": stages, "error": ""}


def grid_rows(with_ls=True, derived=True, executions=("paper", "pipelined")):
    """Strategy i (S1 = 0) takes 1000 + 10 i + robots + seed s (halved in PIPELINED mode),
    LS 50 s less than S1 (so LS is the best), 100 ms per strategy and 400 ms for LS.
    AUTO: LS's plan, derived from the 18 rows (execute 17 * 100 + 400 ms), or planned
    (700 ms) without LS."""
    rows = []
    for execution in executions:
        scale = 0.5 if execution == "pipelined" else 1.0
        for robots in ROBOTS:
            for seed in SEEDS:
                best = 1000.0 + robots + seed
                for i, s in enumerate(STRATEGIES):
                    rows.append(row(robots, seed, s, execution, scale * (best + 10 * i), 100.0,
                                    "relay_tree=5;cluster_costs=10;order=1;execute=99"))
                if with_ls:
                    rows.append(row(robots, seed, "LS", execution, scale * (best - 50), 400.0,
                                    "relay_tree=5;cluster_costs=10;local_search=400"))
                if derived:
                    rows.append(row(robots, seed, "AUTO", execution, scale * (best - 50), 17 * 100.0 + 400.0,
                                    "derived=18", chosen="LS"))
                else:
                    rows.append(row(robots, seed, "AUTO", execution, scale * best, 700.0,
                                    "relay_tree=5;cluster_costs=10;auto=700", chosen="S1"))
    return rows


def write_csv(path, rows, header=HEADER):
    with open(path, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(header)
        for r in rows:
            writer.writerow([r["relay_posts_filled" if c == "relays_used" else c] for c in header])
    return str(path)


def run_plot(tmp_path, *args):
    out = tmp_path / "out"
    result = subprocess.run([sys.executable, PLOT, *map(str, args), "--out", str(out)], capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    with open(out / "summary.md") as f:
        return f.read(), out


def section(summary, title):
    """The text of one '## title' section."""
    start = summary.index(f"## {title}\n")
    end = summary.find("\n## ", start + 1)
    return summary[start:] if end < 0 else summary[start:end]


def test_ls_rows_are_drawn_and_tabled_and_derived_auto_times_are_marked(tmp_path):
    summary, out = run_plot(tmp_path, write_csv(tmp_path / "grid.csv", grid_rows()))
    assert sorted(os.listdir(out)) == ["fig5_toy_paper.png", "fig5_toy_pipelined.png", "served_toy.png",
                                       "summary.md"]
    assert summary.startswith(f"Rows used: {2 * 2 * 2 * 19} (left out, not OK or not valid: 0).")
    paper = section(summary, "toy, paper execution (2 seeds)")

    # LS ranked with the 17: the best in every cell; the 17's own ranking stays S1, S2, ... C9.
    assert "| S1 | S2 | S3 | S4 | S5 | S6 | S7 | S8 | C1 |" in paper
    assert "Ranked with the 17 (the row above is without it), LS is 1 of 18 (mean rank 1.0)." in paper
    # Per cell, LS against the better of best sequential (S1) and best concurrent (C1: 1000 + 80 + ...).
    # 5 robots: S1 means (1006 + 1007) / 2 = 1006.5 s, LS 956.5 s: +5.0 %.
    assert ("| centre | 5 | 10 | S1 1006 s | C1 1086 s | -7.9 % | 956 s | +5.0 % |" in paper
            or "| centre | 5 | 10 | S1 1007 s | C1 1087 s | -7.9 % | 957 s | +5.0 % |" in paper)
    # LS against the best of the 17 per instance: 50 / 1006 .. 50 / 1012, all 4 instances shorter.
    assert ("| robots | LS gain over the best of the 17 | instances where LS is shorter | "
            "LS gain over the best sequential | AUTO gain over the best of the 17 |") in paper
    assert "| 5 | +5.0 % | 2 of 2 | +5.0 % | +5.0 % |" in paper
    assert "| 10 | +4.9 % | 2 of 2 | +4.9 % | +4.9 % |" in paper
    assert "AUTO's mean gain over LS: 0.0 % (median 0.0 %, 4 instances)." in paper
    assert "AUTO's picks: LS 4." in paper

    # Table 2: allocation 10 + 100 ms; LS 10 + 400 ms; AUTO derived 10 + 2100 ms, with its note.
    assert ("| goals | relay tree | allocation, 5 robots | allocation, 10 robots | LS, 10 robots | "
            "AUTO, 10 robots, derived: sum of the plans AUTO compares¹ |") in paper
    assert "| 10 | 0.005 | 0.110 | 0.110 | 0.410 | 2.110 |" in paper
    assert "¹ Not a measured AUTO run" in paper
    assert 'stages "derived=<n>", n = 18 here' in paper
    assert "measured apart" not in paper

    # PIPELINED halves every time: LS apart from the 17.
    pipelined = section(summary, "PIPELINED over PAPER")
    assert "toy, single strategies (S1…C9): mean gain 50.0 % (median 50.0 %, 68 pairs)." in pipelined
    assert "toy, LS: mean gain 50.0 % (median 50.0 %, 4 pairs)." in pipelined
    assert "toy, AUTO: mean gain 50.0 % (median 50.0 %, 4 pairs)." in pipelined


def test_planned_auto_timing_measured_apart_gets_its_own_column(tmp_path):
    grid = write_csv(tmp_path / "grid.csv", grid_rows(executions=("paper",)))
    planned = [r for r in grid_rows(with_ls=False, derived=False, executions=("paper",)) if r["strategy"] == "AUTO"]
    timing = write_csv(tmp_path / "auto.csv", planned)
    summary, _ = run_plot(tmp_path, grid, "--auto-timing", timing)
    assert "AUTO, 10 robots, derived: sum of the plans AUTO compares¹ | AUTO, 10 robots, planned, measured apart² |" \
        in summary
    assert "| 10 | 0.005 | 0.110 | 0.110 | 0.410 | 2.110 | 0.710 |" in summary
    assert "² Planned AUTO calls (relayctl eval --replan-auto) measured apart from this grid" in summary
    assert "2 calls, seeds 1, 2" in summary
    # Its mission times are not read: AUTO is still LS's plan.
    assert "AUTO's picks: LS 4." in summary


def test_a_legacy_file_without_ls_gives_the_old_tables(tmp_path):
    path = write_csv(tmp_path / "legacy.csv", grid_rows(with_ls=False, derived=False, executions=("paper",)),
                     LEGACY_HEADER)
    summary, out = run_plot(tmp_path, path)
    assert sorted(os.listdir(out)) == ["fig5_toy_paper.png", "served_toy.png", "summary.md"]
    for ls_text in ("LS against the best", "LS, 10 robots", "Ranked with the 17", "gain over LS", "| LS gain |"):
        assert ls_text not in summary
    assert "| goals | relay tree | allocation, 5 robots | allocation, 10 robots | AUTO, 10 robots, planned |" \
        in summary
    assert "| 10 | 0.005 | 0.110 | 0.110 | 0.710 |" in summary
    assert "¹" not in summary
    assert "| centre | 5 | 10 | S1 1006 s | C1 1086 s | -7.9 % |\n" in summary \
        or "| centre | 5 | 10 | S1 1007 s | C1 1087 s | -7.9 % |\n" in summary


def test_the_fig5_axis_has_ls_only_when_the_rows_do():
    spec = importlib.util.spec_from_file_location("plot", PLOT)
    plot = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(plot)
    assert plot.plotted_strategies([{"strategy": "S1"}, {"strategy": "LS"}]) == STRATEGIES + ["LS", "AUTO"]
    assert plot.plotted_strategies([{"strategy": "S1"}]) == STRATEGIES + ["AUTO"]
    assert plot.derived_count({"stages": "derived=37"}) == 37
    assert plot.derived_count({"stages": "relay_tree=1;auto=2"}) is None


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-q"]))
