"""Where the package's executables (the C++ tools and nodes) are: the one search every script,
test and rostest check node uses."""
import glob
import os
import shutil

PACKAGE = "multi_robot_guidance"
# This checkout (the real path: the build reaches the source through links).
_REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))


def find_program(name, env_var=None):
    """The executable `name`, else None: the file named by the environment variable `env_var`
    when it is set, then lib/multi_robot_guidance/ of each catkin devel or install prefix on
    CMAKE_PREFIX_PATH (what a sourced setup.bash and ctest's env.sh set), then PATH, then the
    build folders of this checkout (build/devel, build*/devel)."""
    if env_var and os.environ.get(env_var):
        return os.environ[env_var]
    candidates = [os.path.join(prefix, "lib", PACKAGE, name)
                  for prefix in os.environ.get("CMAKE_PREFIX_PATH", "").split(os.pathsep) if prefix]
    on_path = shutil.which(name)
    if on_path:
        candidates.append(on_path)
    candidates += sorted(glob.glob(os.path.join(_REPO, "build*", "devel", "lib", PACKAGE, name)))
    candidates += sorted(glob.glob(os.path.join(_REPO, "build", "*", "devel", "lib", PACKAGE, name)))
    for candidate in candidates:
        if os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return os.path.abspath(candidate)
    return None


def require_program(name, env_var=None):
    """find_program, or an AssertionError saying where it looked (for tests)."""
    path = find_program(name, env_var)
    if path is None:
        raise AssertionError("%s not found (CMAKE_PREFIX_PATH, PATH, build*/devel of the checkout%s)"
                             % (name, ", $" + env_var if env_var else ""))
    return path
