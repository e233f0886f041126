"""Ray for a training run: a local instance, or a cluster at an address.

Ray replaces a loopback address (127.0.0.1, localhost) by the machine's
network address before it connects, so a driver told 127.0.0.1 looked for the
cluster elsewhere and hung. For a loopback address, and for the local
instance, Ray runs as it does on one machine: every address on 127.0.0.1.

`ray start --head` turns on Ray's token authentication where a token is at
hand (`~/.ray/auth_token`, which any local Ray writes), but a driver that joins
sends it only when told, so a run joining a cluster presents the token it
finds as `ray start` would.
"""

import contextlib
import ipaddress
import os
import pathlib
import socket

import ray
from ray import _raylet as raylet
from ray import cluster_utils
from ray._private import ray_constants


class ClusterError(Exception):
  """The cluster is not there, or it cannot place the workers."""


def _is_loopback(host):
  if host == 'localhost':
    return True
  try:
    return ipaddress.ip_address(host).is_loopback
  except ValueError:
    return False


# Ray's names for the token and its mode.
_TOKEN_SOURCES = ('RAY_AUTH_TOKEN', 'RAY_AUTH_TOKEN_PATH')
_TOKEN_FILE = pathlib.Path('~/.ray/auth_token')
_NEEDS_TOKEN = ('a cluster started with a token needs it here: copy its head node\'s '
                '~/.ray/auth_token to this machine\'s, or set RAY_AUTH_TOKEN to it')


def _present_token():
  """Sets RAY_AUTH_MODE=token where it is unset and a token is at hand, as `ray start` does."""
  if 'RAY_AUTH_MODE' not in os.environ and (
      any(os.environ.get(name) for name in _TOKEN_SOURCES) or _TOKEN_FILE.expanduser().is_file()):
    os.environ['RAY_AUTH_MODE'] = 'token'
    raylet.Config.initialize('')  # Ray read the mode when it was imported.


@contextlib.contextmanager
def _quiet_stderr():
  """Ray's C++ client logs each failed try to join on fd 2; a failure is told once, after."""
  saved, devnull = os.dup(2), os.open(os.devnull, os.O_WRONLY)
  os.dup2(devnull, 2)
  try:
    yield
  finally:
    os.dup2(saved, 2)
    os.close(saved)
    os.close(devnull)


def start(address, num_workers):
  """Starts a local Ray on 127.0.0.1, or joins the cluster at `address` (host:port).

  Raises:
    ClusterError: if `address` is not host:port, nothing answers there, the
      cluster refuses this process's token (or its lack), or it has fewer
      CPUs than `num_workers` (one each).
  """
  host = None
  if address:
    host, colon, port = address.rpartition(':')
    if not colon or not host or not port.isdigit():
      raise ClusterError(f'--ray_address must be host:port, got {address!r}')
    try:  # Ray itself would retry for minutes.
      socket.create_connection((host, int(port)), timeout=5).close()
    except OSError as e:
      raise ClusterError(f'no Ray cluster answers at {address} ({e.strerror or e}); '
                         f'start one there with `ray start --head --port={port}`') from None
  if host is None or _is_loopback(host):
    ray_constants.ENABLE_RAY_CLUSTER = False  # Read by Ray when it resolves addresses.
    _present_token()
  try:
    with _quiet_stderr() if address else contextlib.nullcontext():
      # 'local': a new instance even where another Ray runs on this machine.
      ray.init(address=address or 'local', num_cpus=None if address else num_workers,
               include_dashboard=False, log_to_driver=False, logging_level='ERROR')
  except (ConnectionError, RuntimeError, ray.exceptions.AuthenticationError) as e:
    if not address:
      raise
    raise ClusterError(f'the Ray cluster at {address} did not let this process join '
                       f'({str(e).splitlines()[0]}); {_NEEDS_TOKEN}') from None
  cpus = ray.cluster_resources().get('CPU', 0)
  if cpus < num_workers:
    ray.shutdown()
    raise ClusterError(f'{num_workers} workers need {num_workers} CPUs, one each; the '
                       f'cluster at {address} has {cpus:g}')


@contextlib.contextmanager
def loopback_cluster(nodes, cpus_per_node=1):
  """A Ray cluster of `nodes` nodes on 127.0.0.1, for tests and benchmarks; yields its address."""
  enabled = ray_constants.ENABLE_RAY_CLUSTER
  ray_constants.ENABLE_RAY_CLUSTER = False
  nodes_cluster = cluster_utils.Cluster(
      initialize_head=True, head_node_args=dict(num_cpus=cpus_per_node, include_dashboard=False))
  try:
    for _ in range(nodes - 1):
      nodes_cluster.add_node(num_cpus=cpus_per_node)
    yield nodes_cluster.address
  finally:
    nodes_cluster.shutdown()
    ray_constants.ENABLE_RAY_CLUSTER = enabled
