# The paper's Sect. 6 grid (Fig. 5, Table 2) on the embedded office map:
#   relayctl eval --config tests/eval/paper.yaml --out tests/eval/results/office.csv
# (the same as `relayctl eval` without --config). Columns: client/eval_runner.h.
maps:
  - name: office
    file: default               # the embedded map (core/grid/scenarios.h)
    base_stations: [extreme, centre]
robots: [5, 10, 20, 50]
goals: [100, 200, 500]          # uniform over the free cells reachable from the BS
seeds: {first: 1, count: 10}
strategies: [all, LS, AUTO]     # S1…S8, C1…C9, LS, then AUTO (derived from the others: eval_runner.h)
executions: [paper]
speed_mps: 0.2
range_m: 10
service_time_s: 0
tour_budget_ms: 1000            # the tour solvers stop on their effort limits, not the clock
threads: 2
