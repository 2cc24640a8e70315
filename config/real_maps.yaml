# Parameters per SLAM-made map: the map preprocessing (map_preprocessing.h, build_graph and
# check_graph flags of the same names) and graph building parameters used for it, and the graph
# sanity rules (graph_sanity.h) the graph built with them is known to fail, with why.
#
# Keys are map file stems. The real maps (intel, willow) are reference data in
# ../shared/reference/real/ and are never copied into this repository: scripts take the map path
# as an argument (scripts/real_map_pipeline.sh MAP.yaml OUT_DIR) and look their parameters up
# here by the map's stem. test/test_graph_sanity.cpp builds each map listed here that it finds
# and checks that exactly the rules under known_failures fail (a rule listed there that passes
# fails the test too, so a fixed builder is noticed and the entry removed).
#
# Numbers and pictures: docs/real_maps.md.

intel:
  # Intel Research Lab, Seattle: 579 x 581 cells at 0.1 m (thresholds 0.2 / 0.05: grey 230 is
  # unknown). Clutter in the rooms is dark cores inside unknown halos; walls are mostly whole.
  preprocess:
    min_obstacle_area: 0.1   # m^2: lone occupied specks (< 10 cells) in free space become free
    min_free_area: 2.0       # m^2: free pockets smaller than a closet become occupied
    close_gap_width: 0.5     # m: wall gaps narrower than this are closed (doors are >= 0.8 m)
  graph_builder: &slam_builder
    # The builder's fixes for SLAM-made maps (docs/graph_generation.md, docs/real_maps.md):
    # merge any two vertices closer than 2 m, not only those joined by an edge, and repeat
    # until none is left; no nudge closer than 2 m to a visible vertex; after pass 5 drop or
    # reroute (via lines of sight along a free path) every edge that is not a line of sight,
    # and remove the close pairs that leaves. With the paper's defaults 33 of 156 edges are
    # blocked and 4 visible pairs are 1.29-1.99 m apart; with these every rule passes.
    merge_along_edges_only: false
    merge_repeat: true
    nudge_keep_separation: true
    repair_blocked_edges: true
  sanity: {}                 # the defaults of graph_sanity.h
  known_failures: {}

willow:
  # Willow Garage: 1165 x 945 cells at 0.05 m. Walls are thin and broken (no occupied component
  # larger than 95 cells), the outside is unknown, the rooms are speckled with unknown cells.
  preprocess:
    min_obstacle_area: 0.1
    min_free_area: 2.0
    close_gap_width: 0.5
  graph_builder: *slam_builder
  sanity: {}
  # With the paper's defaults 39 of 153 edges are blocked and 5 visible pairs are from 1.51 m
  # apart; with the fixes every rule passes (docs/real_maps.md).
  known_failures: {}

# The project's noisy test maps (scripts/make_noisy_map.py, maps/noisy_*.yaml) with the
# preprocessing the maps helper suggests for them (test/test_map_preprocessing.cpp,
# docs/maps.md).
noisy_grid:
  preprocess:
    min_obstacle_area: 0.02
    min_free_area: 5.0
    close_gap_width: 0.3
  # With the defaults one corridor crossing keeps two vertices 1.35 m apart that see each
  # other but are not joined by an edge (pass 3 merges along edges only, as the authors did),
  # and on noisy_open_spaces pass 4 (nudge within 0.25 m) moves two pairs to 1.95 m and
  # 1.999 m; the fixes above pass every rule with all edges lines of sight.
  graph_builder: *slam_builder
  sanity: {}
  known_failures: {}

noisy_open_spaces:
  preprocess:
    min_obstacle_area: 0.02
    min_free_area: 5.0
    close_gap_width: 0.3
  graph_builder: *slam_builder
  sanity: {}
  known_failures: {}
