"""Where the evaluation's trials run: in this process, on a multiprocessing pool, or as Ray tasks.

Every backend is a generator of trial results in completion order; the caller sorts before it aggregates, so
results.json does not depend on which backend ran the trials or in which order they finished.

Ray is the engine for more than one machine (`evaluate.sh --ray ADDRESS`): start a cluster with
`ray start --head` on one machine and `ray start --address HEAD:6379` on the others (each with this workspace
set up and launch_scripts/env.bash sourced), then run evaluate.sh on any of them. `--ray local` starts a
one-machine cluster with --jobs CPUs for this run and stops it at the end.
"""
import multiprocessing as mp
import os
import socket

RAY_PORT = 6379           # `ray start --head` listens here unless told otherwise
CONNECT_TIMEOUT_S = 5.0   # an unreachable head is reported after this, instead of Ray's long retry loop


class BackendError(RuntimeError):
    """The backend cannot start (bad address, Ray missing); the message is for the user."""


def _worker(spec):
    os.environ.setdefault('OMP_NUM_THREADS', '1')
    from hf_evaluation.runner import run_trial
    return run_trial(spec)


def crashed_result(spec, error):
    """The result of a trial whose worker died: reported with its seed, never aggregated (ok=False)."""
    return {'ok': False, 'error': error, 'variant': spec.variant, 'condition': spec.condition, 'world': spec.world,
            'trial': spec.trial, 'seed': spec.seed, 'wall_s': 0.0}


def run_serial(specs):
    for s in specs:
        yield _worker(s)


def run_pool(specs, jobs):
    pool = mp.get_context('fork').Pool(jobs, maxtasksperchild=20)
    try:
        for r in pool.imap_unordered(_worker, specs, chunksize=1):
            yield r
        pool.close()
    finally:
        pool.terminate()
        pool.join()


def parse_address(address):
    """'host', 'host:port' or 'ray://host:port' -> (host, port); ValueError with the reason otherwise."""
    a = address.strip()
    if a.startswith('ray://'):
        a = a[len('ray://'):]
    host, _, port = a.rpartition(':') if ':' in a else (a, '', str(RAY_PORT))
    if not host:
        raise ValueError('no host in %r' % address)
    try:
        port = int(port)
    except ValueError:
        raise ValueError('port %r of %r is not a number' % (port, address))
    if not 0 < port < 65536:
        raise ValueError('port %d of %r is out of range' % (port, address))
    return host, port


def check_reachable(address, timeout=CONNECT_TIMEOUT_S):
    """Raise BackendError unless a TCP connection to the Ray head opens within `timeout` s."""
    try:
        host, port = parse_address(address)
    except ValueError as err:
        raise BackendError('--ray %s: %s (expected HOST:PORT, e.g. 10.0.0.5:6379, or "local")' % (address, err))
    try:
        socket.create_connection((host, port), timeout=timeout).close()
    except OSError as err:
        raise BackendError('--ray %s: no Ray head reachable at %s:%d within %.0f s (%s); start one with '
                           '`ray start --head --port %d` there, or use --ray local' % (
                               address, host, port, timeout, err, port))
    return address.strip() if address.strip().startswith('ray://') else '%s:%d' % (host, port)


def _import_ray():
    try:
        import ray
    except ImportError as err:
        raise BackendError('--ray needs the ray package (%s): run launch_scripts/setup.sh (full set-up)' % err)
    return ray


def run_ray(specs, address, jobs):
    """Each trial as one Ray task (1 CPU). address 'local': a cluster of `jobs` CPUs just for this run."""
    ray = _import_ray()
    env = {'OMP_NUM_THREADS': '1', 'OPENBLAS_NUM_THREADS': '1', 'MKL_NUM_THREADS': '1'}
    if address == 'local':
        ray.init(num_cpus=jobs, include_dashboard=False, log_to_driver=False, runtime_env={'env_vars': env})
    else:
        target = check_reachable(address)
        try:
            ray.init(address=target, log_to_driver=False, runtime_env={'env_vars': env})
        except (ConnectionError, RuntimeError) as err:   # something listens there, but not a Ray head
            raise BackendError('--ray %s: cannot join a Ray cluster there (%s: %s)' % (
                address, type(err).__name__, str(err).splitlines()[0]))
    print('evaluate: Ray cluster with %d CPU(s)' % int(ray.cluster_resources().get('CPU', 0)), flush=True)
    try:
        task = ray.remote(num_cpus=1, max_retries=0)(_worker)
        pending = {task.remote(s): s for s in specs}
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            spec = pending.pop(done[0])
            try:
                yield ray.get(done[0])
            except Exception as err:   # the worker process died (segfault, OOM kill): the trial is not counted
                yield crashed_result(spec, 'worker crashed: %s: %s' % (type(err).__name__,
                                                                      str(err).splitlines()[0] if str(err) else ''))
    finally:
        ray.shutdown()


def run_trials(specs, jobs, ray_address=None):
    if ray_address:
        return run_ray(specs, ray_address, jobs)
    if jobs == 1:
        return run_serial(specs)
    return run_pool(specs, jobs)
