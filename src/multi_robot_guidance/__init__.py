"""The project's Python code: the modules behind the command-line programs of scripts/ and the
simulated_human node of nodes/ (each a thin main importing from here), and what the Python tests
and rostest check nodes share.

  files               atomic file output (write_atomically, write_with)
  programs            where the C++ tools and nodes are (find_program)
  pgm                 the PGM reader (and writer) of the map tools
  reference           where the reference data is (MRG_REFERENCE_DIR)
  human_model         the paper's human motion model, written again independently of the C++ core
  draw_map, make_building, make_noisy_map, map_preview
                      drawing the project's maps from descriptions, noisy copies, previews
  summarize_experiment, plot_experiment, plot_scaling
                      tables and plots of the experiments
  dask_solve_policies policies computed on a Dask cluster
  simulated_human, watch_guidance, guidance_recorder
                      the simulated person node, watching a live episode, recording the loop's
                      topics (rostest check nodes)

catkin_python_setup() (setup.py) puts this package on the devel space's PYTHONPATH merged with the
generated messages and services: multi_robot_guidance.msg and multi_robot_guidance.srv.
Importing the package imports nothing else: ROS is needed only by the ROS modules.
"""
