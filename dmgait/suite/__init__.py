"""A collection of finger-gaiting environments, loaded like `dm_control.suite`.

    from dmgait import suite
    env = suite.load('hand', 'gait_cube_z', task_kwargs={'random': 0})
"""

import inspect

from dmgait.suite import hand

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
    task_kwargs: optional task settings: `init`, `observations`, `noise`,
      `perturbation_force`, `perturbation_rate`, `action_scale`,
      `log_observables`, `random` (the seed), and for SGS `bank_size`,
      `cache_dir`, `settle_time`. See `dmgait.suite.hand.gait`.
    environment_kwargs: optional keyword arguments of the composer Environment.

  Raises:
    ValueError: an unknown domain, task or option.
  """
  if domain_name not in _DOMAINS:
    raise ValueError(f'Unknown domain {domain_name!r}; allowed: {", ".join(_DOMAINS)}.')
  tasks = _DOMAINS[domain_name].SUITE
  if task_name not in tasks:
    raise ValueError(f'Unknown task {task_name!r} of domain {domain_name!r}; '
                     f'allowed: {", ".join(sorted(tasks))}.')
  task_kwargs = dict(task_kwargs or {})
  unknown = set(task_kwargs) - set(hand.TASK_OPTIONS)
  if unknown:
    raise ValueError(f'Unknown task_kwargs {sorted(unknown)}; allowed: '
                     f'{", ".join(hand.TASK_OPTIONS)}.')
  return tasks[task_name](environment_kwargs=environment_kwargs, **task_kwargs)
