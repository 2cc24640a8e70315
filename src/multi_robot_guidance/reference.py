"""Where the reference data is (the authors' maps, graphs and Experiment-1 instances; read where
it is, never copied into the repository): the one setting is the environment variable
MRG_REFERENCE_DIR; unset, it is ../shared/reference beside the checkout this package is in.
The C++ tests read the same variable (test/reference_data.h), and so do the shell scripts.
"""
import os

ENV_VAR = "MRG_REFERENCE_DIR"


def reference_dir():
    """$MRG_REFERENCE_DIR, else ../shared/reference beside this checkout (found from the real
    path of this file, src/multi_robot_guidance/reference.py; meaningless for an installed
    package, which needs the variable)."""
    explicit = os.environ.get(ENV_VAR)
    if explicit:
        return explicit
    checkout = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))
    return os.path.normpath(os.path.join(checkout, "..", "shared", "reference"))


def missing(looked_at):
    """The reason a test gives when it skips because `looked_at` is absent."""
    return ("reference data not found at %s (set %s to the reference folder; default "
            "../shared/reference beside the checkout)" % (looked_at, ENV_VAR))
