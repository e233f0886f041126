"""A collection of finger-gaiting environments, loaded like `dm_control.suite`.

    from dmgait import suite
    env = suite.load('hand', 'gait_cube_z', task_kwargs={'random': 0})
"""

import inspect

from dmgait.suite import hand  # pylint: disable=unused-import  # Found by locals() below.

_DOMAINS = {name: module for name, module in locals().items()
            if inspect.ismodule(module) and hasattr(module, 'SUITE')}

ALL_TASKS = tuple(sorted((domain, task) for domain, module in _DOMAINS.items()
                         for task in module.SUITE))

TASKS_BY_DOMAIN = {domain: tuple(sorted(module.SUITE))
                   for domain, module in _DOMAINS.items()}


def load(domain_name, task_name, task_kwargs=None, environment_kwargs=None):
  """Returns an environment from a domain name, a task name and optional settings.

  Args:
    domain_name: a domain name (`hand`).
    task_name: a task of that domain, such as `gait_cube_z`.
    task_kwargs: optional task settings, the fields of
      `dmgait.suite.hand.TaskOptions` (`init`, `observations`, `noise`,
      `random` for the seed, ...).
    environment_kwargs: optional keyword arguments of the composer Environment.

  Raises:
    ValueError: an unknown domain, task or option, or a bad value.
  """
  if domain_name not in _DOMAINS:
    raise ValueError(f'Unknown domain {domain_name!r}; allowed: {", ".join(_DOMAINS)}.')
  tasks = _DOMAINS[domain_name].SUITE
  if task_name not in tasks:
    raise ValueError(f'Unknown task {task_name!r} of domain {domain_name!r}; '
                     f'allowed: {", ".join(sorted(tasks))}.')
  return tasks[task_name](environment_kwargs=environment_kwargs, **dict(task_kwargs or {}))
