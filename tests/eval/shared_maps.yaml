# The paper's grid on the shared maps (../shared/maps, beside the checkout; run
# from the repository top), reduced to one seed and S1, C1, AUTO: a row on the
# 0.03-0.05 m maps costs seconds to a minute (the coverage areas hold 10^5 cells).
#   relayctl eval --config tests/eval/shared_maps.yaml --out tests/eval/results/shared_maps.csv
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
seeds: [1]
strategies: [S1, C1, AUTO]
executions: [paper]
speed_mps: 0.2
range_m: 10
tour_budget_ms: 1000
hop_bound: false                # LineOfSightHops takes minutes on the 0.05 m maps
threads: 2
