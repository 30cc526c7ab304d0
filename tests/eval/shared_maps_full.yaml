# The paper's whole grid on the shared maps (../shared/maps, beside the checkout; run from the
# repository top): the 17 strategies, LS and AUTO (derived) in both modes, 10 seeds. Restartable; run
# it seed by seed with --seeds to spread the cost (a 0.03-0.05 m map row costs seconds to a minute):
#   relayctl eval --config tests/eval/shared_maps_full.yaml --seeds 1-3 --out tests/eval/results/shared_maps_full.csv
# Each map's BS is "centre": the free cell nearest the grid centre within the
# largest 4-connected free component (NearestFreeToCentreOfLargestComponent).
maps:
  - name: willow
    file: ../shared/maps/willow_garage/willow-2010-02-18-0.10.yaml
  - name: avz
    file: ../shared/maps/uos_avz/avz.yaml
  - name: warehouse
    file: ../shared/maps/nav2_warehouse/warehouse.yaml
  - name: room64
    file: ../shared/maps/movingai/room-64-64-16.map
    resolution: 0.2
robots: [5, 10, 20, 50]
goals: [100, 200, 500]
seeds: {first: 1, count: 10}
strategies: [all, LS, AUTO]
executions: [paper, pipelined]
speed_mps: 0.2
range_m: 10
tour_budget_ms: 1000
hop_bound: false                # LineOfSightHops takes minutes on the 0.05 m maps
threads: 2
