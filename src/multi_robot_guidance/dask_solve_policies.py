"""Precompute a map's policies on a Dask cluster: the goals are cut into shards, each shard is a
Dask task that runs the solve_policies executable (`--shard I/N`) on some worker, and the shards'
index parts are merged (`solve_policies --merge-shards`) into the index.yaml a single
solve_policies run writes. The policy files are the same bytes as a single run's apart from
each file's timing region (docs/policy_files.md); the index is the same apart from the recorded
solve seconds.

Usage:
    dask_solve_policies.py --map MAP.yaml --graph GRAPH.yaml --out DIR
                           (--scheduler tcp://HOST:PORT | --local-workers N)
                           [--tasks N] [--goals all|3,7,12] [--max-robots 5] [--model exp1]
                           [--threads-per-task 1] [--gather-bytes] [--retries 1]
                           [--solve-policies PATH] [--keep-parts] [--quiet]
                           [-- more solve_policies flags, e.g. --visibility-range 30]

Cluster:
    --scheduler tcp://HOST:PORT   use a running cluster (dask-scheduler + dask-worker processes)
    --local-workers N             start a LocalCluster of N worker processes (one thread each)
                                  listening on 127.0.0.1 only, without a dashboard

Where the files go:
    By default every worker writes into DIR itself: DIR, MAP, GRAPH and the executable must be
    the same paths on every worker (a shared file system), and each task runs in this
    program's working directory, so relative paths mean what they mean here (the index records
    MAP and GRAPH as given, like a single run from here).
    With --gather-bytes nothing needs to be shared but the executable: the map (YAML and image)
    and graph go to the workers as bytes, each task solves into a temporary folder on its
    worker and sends the files back, and they are written into DIR here (atomically). The
    index parts are given back the MAP and GRAPH paths as given here.

Tasks: --tasks N shards (default: twice the cluster's worker threads, at most one per goal).
A task runs `solve_policies ... --shard I/N --threads T --quiet` (T = --threads-per-task);
a failing task is retried --retries times, then the run stops with the task's error and no
index is written. Stale index parts and the index.yaml of an earlier run in DIR are removed
first (the new files would make that index stale; the merge writes the new one); the parts are
removed after the merge unless --keep-parts. An incomplete index part (docs/policy_files.md: the
solve_policies run that wrote it did not finish) is refused.

Exit status: 0 done, 1 a task or the merge failed, 2 bad command line.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

from multi_robot_guidance.files import write_atomically
from multi_robot_guidance.programs import find_program

PART_PATTERN = re.compile(r"^index\.part-(\d+)-of-(\d+)\.yaml$")


class RunnerError(Exception):
    """A failure to report as 'dask_solve_policies: message' with exit status 1."""


def quoted(text):
    """The index's string quoting (policy_solving.cpp quoted()): the same bytes."""
    out = ['"']
    for c in text:
        if c in ('"', "\\"):
            out.append("\\")
        if c == "\n":
            out.append("\\n")
            continue
        out.append(c)
    out.append('"')
    return "".join(out)


def incomplete_index_problem(text):
    """Why an index (part) is incomplete (its 'incomplete:' line, written by a solve_policies run
    before its first policy file and replaced by the whole index at its end), or None."""
    for line in text.splitlines():
        if line.startswith("incomplete: "):
            return line[len("incomplete: "):].strip().strip('"')
    return None


def find_executable(name, explicit):
    """The executable `name`: `explicit` (its --NAME flag's value, NAME with dashes), else
    programs.find_program (the catkin prefixes on CMAKE_PREFIX_PATH, PATH, this checkout's build
    folders)."""
    flag = "--" + name.replace("_", "-")
    if explicit:
        if not (os.path.isfile(explicit) and os.access(explicit, os.X_OK)):
            raise RunnerError(f"{flag}: {explicit} is not an executable file")
        return os.path.abspath(explicit)
    found = find_program(name)
    if found:
        return found
    raise RunnerError(f"{name} not found (source a devel/setup.bash, or give {flag} PATH)")


def require_map_and_graph(args):
    """RunnerError unless --map and --graph name existing files (before any cluster starts)."""
    for path, what in ((args.map, "--map"), (args.graph, "--graph")):
        if not os.path.isfile(path):
            raise RunnerError(f"{what}: {path} does not exist")


def count_vertices(graph_path):
    """Vertex count of a graph YAML (a list of {id, x, y, edges}), for the default task count."""
    import yaml

    try:
        with open(graph_path, "r", encoding="utf-8") as handle:
            data = yaml.safe_load(handle)
    except OSError as err:
        raise RunnerError(f"{graph_path}: cannot read graph: {err.strerror}")
    except yaml.YAMLError as err:
        raise RunnerError(f"{graph_path}: not YAML: {err}")
    if not isinstance(data, list) or not data:
        raise RunnerError(f"{graph_path}: not a graph (expected a non-empty list of vertices)")
    return len(data)


def goal_count(goals_text, num_vertices):
    if goals_text.strip() == "all":
        return num_vertices
    ids = {t for t in re.split(r"[\s,\[\]]+", goals_text) if t}
    return max(1, len(ids))


def map_image_path(map_yaml):
    """The image a map YAML names, resolved as the map loader does (relative to the YAML)."""
    import yaml

    try:
        with open(map_yaml, "r", encoding="utf-8") as handle:
            meta = yaml.safe_load(handle)
    except OSError as err:
        raise RunnerError(f"{map_yaml}: cannot read map: {err.strerror}")
    if not isinstance(meta, dict) or not isinstance(meta.get("image"), str):
        raise RunnerError(f"{map_yaml}: no 'image' field")
    image = meta["image"]
    return image, (image if os.path.isabs(image) else os.path.join(os.path.dirname(map_yaml), image))


def read_bytes(path):
    try:
        with open(path, "rb") as handle:
            return handle.read()
    except OSError as err:
        raise RunnerError(f"{path}: cannot read: {err.strerror}")


def run_shard(task):
    """One Dask task: solve_policies for shard task['shard'] of task['count']. Runs on a worker;
    returns a small report (and the files, with gather)."""
    import os
    import socket
    import subprocess
    import tempfile
    import time

    start = time.time()
    shard = f"{task['shard']}/{task['count']}"
    host = socket.gethostname()
    args = list(task["args"])
    scratch = None
    try:
        if task["payload"] is None:
            cwd = task["cwd"]
            if not os.path.isdir(cwd):
                raise RuntimeError(f"shard {shard} on {host}: working directory {cwd} does not exist there "
                                   "(use absolute paths on a shared file system, or --gather-bytes)")
            out_dir = task["out"]
        else:
            scratch = tempfile.mkdtemp(prefix="dask_solve_policies.")
            cwd = scratch
            for name, data in task["payload"].items():
                with open(os.path.join(scratch, name), "wb") as handle:
                    handle.write(data)
            out_dir = os.path.join(scratch, "out")
        cmd = [task["exe"]] + args + ["--out", out_dir, "--shard", shard, "--threads",
                                      str(task["threads"]), "--quiet"]
        proc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if proc.returncode != 0:
            raise RuntimeError(f"shard {shard} on {host}: solve_policies exit {proc.returncode}: "
                               f"{proc.stderr.strip() or proc.stdout.strip()}")
        report = {"shard": task["shard"], "host": host, "seconds": time.time() - start, "files": None}
        if scratch is not None:
            part = f"index.part-{task['shard']}-of-{task['count']}.yaml"
            files = {}
            for name in sorted(os.listdir(out_dir)):
                if name.endswith(".policy") or name == part:
                    with open(os.path.join(out_dir, name), "rb") as handle:
                        files[name] = handle.read()
            if part not in files:
                raise RuntimeError(f"shard {shard} on {host}: solve_policies wrote no {part}")
            why = incomplete_index_problem(files[part].decode("utf-8"))
            if why is not None:
                raise RuntimeError(f"shard {shard} on {host}: {part} is an incomplete policy index: {why}")
            # The part records the paths the worker used; give it the ones given here, so the
            # merged index is the one a single run from here writes.
            text = files[part].decode("utf-8").splitlines(keepends=True)
            for i, line in enumerate(text):
                if line.startswith("map_file: "):
                    text[i] = "map_file: " + task["record_map"] + "\n"
                elif line.startswith("graph_file: "):
                    text[i] = "graph_file: " + task["record_graph"] + "\n"
            files[part] = "".join(text).encode("utf-8")
            report["files"] = files
        return report
    finally:
        if scratch is not None:
            import shutil

            shutil.rmtree(scratch, ignore_errors=True)


def open_cluster(args, module):
    """(client, cluster) for --scheduler or --local-workers (cluster None for a running one).
    The tasks of `module` go to the workers by value, not as a reference to the module: a worker
    needs Python, Dask and the executable, not this package. Raises RunnerError when the cluster
    has no workers."""
    import cloudpickle
    from dask.distributed import Client, LocalCluster

    cloudpickle.register_pickle_by_value(module)
    cluster = None
    if args.local_workers is not None:
        cluster = LocalCluster(n_workers=args.local_workers, threads_per_worker=1, processes=True,
                               host="127.0.0.1", scheduler_port=0, dashboard_address=None,
                               silence_logs=40)
        client = Client(cluster)
    else:
        client = Client(args.scheduler, timeout=30)
    if sum(client.nthreads().values()) == 0:
        address = client.scheduler.address
        close_cluster(client, cluster)
        raise RunnerError(f"the cluster at {address} has no workers")
    return client, cluster


def close_cluster(client, cluster):
    client.close()
    if cluster is not None:
        cluster.close()


def reports_as_completed(futures):
    """The tasks' results as they come; the first task that failed after its retries cancels the
    others and raises RunnerError with its error."""
    from dask.distributed import as_completed

    try:
        for future in as_completed(futures):
            yield future.result()
    except Exception as err:
        for f in futures:
            f.cancel()
        raise RunnerError(str(err))


def add_cluster_arguments(parser):
    """--scheduler | --local-workers, --tasks, --retries and --quiet, shared by the runners."""
    cluster = parser.add_mutually_exclusive_group(required=True)
    cluster.add_argument("--scheduler", help="tcp://HOST:PORT of a running Dask scheduler")
    cluster.add_argument("--local-workers", type=int, help="start a LocalCluster on 127.0.0.1")
    parser.add_argument("--tasks", type=int, default=0, help="number of shards (default: 2 x threads)")
    parser.add_argument("--retries", type=int, default=1)
    parser.add_argument("--quiet", action="store_true")


def check_cluster_arguments(parser, args):
    if args.local_workers is not None and args.local_workers < 1:
        parser.error("--local-workers: must be at least 1")
    if args.tasks < 0:
        parser.error("--tasks: must be >= 0")
    if args.retries < 0:
        parser.error("--retries: must be >= 0")
    if args.scheduler is not None and not re.match(r"^[a-z]+://", args.scheduler):
        parser.error("--scheduler: expected an address like tcp://HOST:PORT")


def split_passthrough(argv):
    """(own arguments, the arguments after '--' for the executable)."""
    if "--" in argv:
        cut = argv.index("--")
        return argv[:cut], argv[cut + 1:]
    return argv, []


def parse_args(argv):
    argv, passthrough = split_passthrough(argv)
    parser = argparse.ArgumentParser(
        prog="dask_solve_policies.py",
        description="Precompute policies with solve_policies shards spread over a Dask cluster.")
    parser.add_argument("--map", required=True)
    parser.add_argument("--graph", required=True)
    parser.add_argument("--out", required=True)
    add_cluster_arguments(parser)
    parser.add_argument("--goals", default="all")
    parser.add_argument("--max-robots", type=int, default=5)
    parser.add_argument("--model", default="exp1")
    parser.add_argument("--threads-per-task", type=int, default=1)
    parser.add_argument("--gather-bytes", action="store_true")
    parser.add_argument("--solve-policies", default="")
    parser.add_argument("--keep-parts", action="store_true")
    args = parser.parse_args(argv)
    check_cluster_arguments(parser, args)
    if args.threads_per_task < 1:
        parser.error("--threads-per-task: must be at least 1")
    if args.max_robots < 1:
        parser.error("--max-robots: must be at least 1")
    args.passthrough = passthrough
    return args


def run(args):
    log = (lambda *a: None) if args.quiet else (lambda *a: print(*a, flush=True))
    exe = find_executable("solve_policies", args.solve_policies)
    require_map_and_graph(args)
    num_vertices = count_vertices(args.graph)
    goals = goal_count(args.goals, num_vertices)
    os.makedirs(args.out, exist_ok=True)
    # Parts of an earlier run (maybe with another shard count) would confuse the merge, and its
    # index would no longer match the folder once the first new file is written.
    for name in os.listdir(args.out):
        if PART_PATTERN.match(name) or name == "index.yaml":
            os.unlink(os.path.join(args.out, name))

    solve_args = ["--map", args.map, "--graph", args.graph, "--goals", args.goals,
                  "--max-robots", str(args.max_robots), "--model", args.model] + args.passthrough
    payload = None
    if args.gather_bytes:
        image_name, image_path = map_image_path(args.map)
        if os.path.isabs(image_name) or os.path.basename(image_name) != image_name:
            # The worker writes the map beside its YAML under the image's bare name.
            image_name = os.path.basename(image_name)
        map_text = read_bytes(args.map).decode("utf-8")
        map_text = re.sub(r"(?m)^image:.*$", "image: " + image_name, map_text, count=1)
        payload = {"map.yaml": map_text.encode("utf-8"), image_name: read_bytes(image_path),
                   "graph.yaml": read_bytes(args.graph)}
        if image_name in ("map.yaml", "graph.yaml"):
            raise RunnerError(f"{args.map}: its image is called {image_name}; rename it")
        solve_args = ["--map", "map.yaml", "--graph", "graph.yaml"] + solve_args[4:]

    t0 = time.time()
    client, cluster = open_cluster(args, sys.modules[__name__])
    try:
        threads = sum(client.nthreads().values())
        count = args.tasks or 2 * threads
        count = max(1, min(count, goals))
        log(f"dask_solve_policies: {goals} goals in {count} shards on {len(client.nthreads())} workers "
            f"({threads} threads) at {client.scheduler.address}")
        tasks = [{"exe": exe, "cwd": os.getcwd(), "out": os.path.abspath(args.out), "args": solve_args,
                  "shard": i, "count": count, "threads": args.threads_per_task, "payload": None,
                  "record_map": quoted(args.map), "record_graph": quoted(args.graph)} for i in range(count)]
        if payload is not None:
            # One copy of the map and graph per worker, not one per task.
            [scattered] = client.scatter([payload], broadcast=True, hash=False)
            futures = [client.submit(_run_with_payload, t, scattered, key=f"solve-shard-{t['shard']}-of-{count}",
                                     pure=False, retries=args.retries) for t in tasks]
        else:
            futures = [client.submit(run_shard, t, key=f"solve-shard-{t['shard']}-of-{count}", pure=False,
                                     retries=args.retries) for t in tasks]
        for done, report in enumerate(reports_as_completed(futures), 1):
            if report["files"]:
                for name, data in report["files"].items():
                    write_atomically(os.path.join(args.out, name), data)
            log(f"  shard {report['shard']}/{count} on {report['host']}: {report['seconds']:.1f} s "
                f"({done}/{count})")
    finally:
        close_cluster(client, cluster)

    merge = subprocess.run([exe, "--out", args.out, "--merge-shards"], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
    if merge.returncode != 0:
        raise RunnerError(f"merge failed: {merge.stderr.strip() or merge.stdout.strip()}")
    if not args.keep_parts:
        for name in os.listdir(args.out):
            m = PART_PATTERN.match(name)
            if m and int(m.group(2)) == count:
                os.unlink(os.path.join(args.out, name))
    log(f"dask_solve_policies: {goals} policies and {os.path.join(args.out, 'index.yaml')} in "
        f"{time.time() - t0:.1f} s")
    return 0


def _run_with_payload(task, payload):
    task = dict(task)
    task["payload"] = payload
    return run_shard(task)


def main(argv):
    args = parse_args(argv[1:])
    try:
        return run(args)
    except RunnerError as err:
        print(f"dask_solve_policies: {err}", file=sys.stderr)
        return 1
