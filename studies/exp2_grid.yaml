# A study file of the browser study (study_server, docs/study.md#the-study-file): the paper's
# Experiment 2 on the project's grid map, with a practice route on the fig1 map. Paths are
# relative to this file.
name: exp2_grid
seed: 1
model: exp2
max_robots: 5
walking_speed: 1.0
time_limit: 300
policy_solver_ns: /policy_solver
conditions: [vi, heuristic]
practice:
  map: ../maps/fig1.yaml
  graph: ../maps/graphs/fig1.yaml
  start_node: 0
  start_dir: 0
  goal: 5
  robots: 2
map: ../maps/grid.yaml
graph: ../maps/graphs/grid.yaml
# one per robot count 1..5, as in the paper
instances:
  - {start_node: 8, start_dir: 0, goal: 40, robots: 1}
  - {start_node: 6, start_dir: 4, goal: 36, robots: 2}
  - {start_node: 42, start_dir: 12, goal: 12, robots: 3}
  - {start_node: 3, start_dir: 4, goal: 47, robots: 4}
  - {start_node: 21, start_dir: 0, goal: 41, robots: 5}
questions:
  - {id: sure, text: "How sure were you of the way?", low: not at all sure, high: completely sure}
  - {id: helpful, text: "How helpful were the robots?", low: not at all helpful, high: very helpful}
  - {id: effort, text: "How easy was it to find the goal?", low: very hard, high: very easy}
