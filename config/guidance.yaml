# Parameters shared by policy_solver and guidance_controller (launch/guidance.launch loads this
# file into both). The two must agree on everything that defines the MDP (map, graph, model,
# max_robots): the controller refuses a policy file solved for another one.
# ~map_file, ~graph_file, ~policy_dir, ~goals, ~policy and ~policy_solver_ns are set by the
# launch file.

# maxRobots of the model: episodes may use 1..max_robots robots
max_robots: 5
# model preset the model fields below start from: exp1 (the paper's Experiment 1) or exp2
# (30 m visibility, no placement at the current node, a visible goal attracts)
model: exp1

# Model fields (ModelParams::fields(); the same names as solve_policies' flags). Left out here so
# that ~model decides them; set one to override the preset.
# visibility_cone: 1.0471975511965976   # rad: Case 1 needs the robot within +- this of curDir
# robot_follow_probability: 0.99        # Case 1 mass on the robot's direction(s)
# gaussian_variance: 0.1                # rad^2: Case 2 sigma^2
# gaussian_share: 0.9                   # Case 2 mass given by the Gaussian weights
# visibility_range: inf                 # m: visible only when nearer (exp2: 30)
# allow_place_at_current: true          # exp2: false
# goal_attracts: false                  # exp2: true
# unknown_blocks_sight: true            # unknown map cells block visibility

# Value iteration (policy_solver only; ValueIterationParams::fields())
gamma: 1.0
epsilon: 0.05        # m
value_floor: -500.0  # m
max_sweeps: 100000
in_place: true
by_level: true

# policy_solver
threads: 0           # 0: every core
reuse: true          # keep policy files whose header still matches

# guidance_controller
frame_id: map
use_tf: false        # follow the tf frame person_frame in frame_id instead of topics only
person_frame: person
tf_rate: 10.0        # Hz
policy_timeout: 120.0  # s to wait for policy_solver's get_policy
