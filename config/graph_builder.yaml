# graph_builder parameters with their defaults (the paper's values where it gives them).
# The graph building and preprocessing part is `build_graph --print-params`; the same names are
# build_graph's flags (--min-clearance ...). ~map_file, ~graph_file and ~images_dir are set by
# launch/graph_builder.launch.

# frame of the published markers
frame_id: map
# publish the "voronoi" (POINTS) and "critical_lines" (LINE_LIST) marker namespaces
publish_voronoi: true
publish_critical_lines: true

# Voronoi points and regions keep further than this from any obstacle [m]
min_clearance: 0.3
# neighbourhood of a critical point: no Voronoi point in it has lower clearance [m]
critical_epsilon: 0.25
# pass 1 splits a vertex whose region is larger into its critical points [m^2]
split_region_size: 15
# pass 3 merges vertices closer than this [m]
vertex_merge_distance: 2
# pass 4 moves a vertex within this distance to see more vertices [m]
nudge_epsilon: 0.25
# pass 5 drops edge uv when another path is at most this times euclidDist(u, v)
edge_merge_factor: 1.05
# pass 4 tie-breaking among equally good points
seed: 0
# unknown cells block line of sight (passes 2 and 4)
unknown_blocks_sight: true
# two nearest obstacles are on different walls when they span at least this angle [rad]
voronoi_basis_angle: 1.7453292519943295
# a critical point's clearance is below this share of its neighbours' mean
critical_clearance_ratio: 0.999
# a critical point's two basis points lie pi +- this apart [rad]
critical_opposite_tolerance: 0.2617993877991494
# pass 1 splits only regions with at least this many neighbours
split_min_neighbours: 3
# pass 3 merges close vertices only when an edge joins them
merge_along_edges_only: true
# pass 3 repeats the merge until no close vertices are left to merge (SLAM maps)
merge_repeat: false
# pass 4 does not move a vertex nearer than vertex_merge_distance to a vertex it sees (SLAM maps)
nudge_keep_separation: false
# after pass 5 drop or reroute (via free-path bends) edges that are not a line of sight (SLAM maps)
repair_blocked_edges: false
# a blocked edge is dropped when the graph joins its ends within this times their free path
repair_detour_factor: 1.5
# worker threads for the distance transform and Voronoi scan (0: one per core)
threads: 0
# occupied specks smaller than this with only free cells around become free (0: off) [m^2]
min_obstacle_area: 0
# free components smaller than this become occupied (0: off) [m^2]
min_free_area: 0
# free passages narrower than this between occupied cells are closed (wall gaps; keep it below door widths; 0: off) [m]
close_gap_width: 0
# treat unknown cells as free space before the other steps
unknown_is_free: false
