"""Ray for a training run: a local instance, or a cluster at an address.

Ray replaces a loopback address (127.0.0.1, localhost) by the machine's
network address before it connects, so a driver told 127.0.0.1 looked for the
cluster elsewhere and hung. For a loopback address, and for the local
instance, Ray runs as it does on one machine: every address on 127.0.0.1.
"""

import contextlib
import ipaddress
import socket

import ray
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


def start(address, num_workers):
  """Starts a local Ray on 127.0.0.1, or joins the cluster at `address` (host:port).

  Raises:
    ClusterError: if `address` is not host:port, nothing answers there, or
      the cluster has fewer CPUs than `num_workers` (one each).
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
  # 'local': a new instance even where another Ray runs on this machine.
  ray.init(address=address or 'local', num_cpus=None if address else num_workers,
           include_dashboard=False, log_to_driver=False, logging_level='ERROR')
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
