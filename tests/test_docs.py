"""The README and the docs name only runs that exist and flags that their commands have.

A path under runs/ that a doc names must be in the checkout (placeholders such
as `runs/<task>` and a user's own `runs/mine/` aside), and every `--flag` of a
`python agents/<script>.py` or `python -m dmgait.<module>` command must be one
that the script defines. The runs that left main are listed in lab.md's
"Removed runs" with the flags of their day, so that section is not read.
"""

import dataclasses
import pathlib
import re

import pytest

from agents.ppo import config as config_module

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOCS = [ROOT / 'README.md', *sorted((ROOT / 'docs').glob('*.md'))]
ABSL = {'help', 'helpfull', 'helpshort', 'helpxml', 'flagfile'}
_COMMAND = re.compile(r'python (?:agents/(\w+)\.py|-m dmgait\.(\w+))')


def _text(doc):
  text = doc.read_text()
  return text.split('\n## Removed runs')[0]


def _flags(script_path):
  """The flags a script defines: its DEFINE_ calls, and PPOConfig's fields for run_ppo."""
  source = script_path.read_text()
  names = set(re.findall(r"DEFINE_\w+\(\s*'(\w+)'", source)) | ABSL
  if 'config_module.define_flags' in source:
    names |= {field.name for field in dataclasses.fields(config_module.PPOConfig)}
  return names


def _segments(text):
  """The code of a doc: each line of its code blocks (with its continuations) and each span."""
  blocks = re.findall(r'^```[^\n]*\n(.*?)^```', text, re.M | re.S)
  for block in blocks:
    yield from block.replace('\\\n', ' ').splitlines()
  yield from re.findall(r'`([^`]+)`', re.sub(r'^```.*?^```', '', text, flags=re.M | re.S))


def _commands():
  for doc in DOCS:
    for segment in _segments(_text(doc)):
      starts = list(_COMMAND.finditer(segment)) + [None]
      for match, after in zip(starts, starts[1:]):
        script, module = match.groups()
        rest = segment[match.end():after.start() if after else None]
        path = ROOT / 'agents' / f'{script}.py' if script else ROOT / 'dmgait' / f'{module}.py'
        yield doc.name, path, re.findall(r'(?<![\w-])--(\w+)', rest)


def test_the_docs_name_commands():
  assert len(list(_commands())) > 20


@pytest.mark.parametrize('doc', DOCS, ids=lambda d: d.name)
def test_every_flag_a_doc_names_is_its_commands(doc):
  for name, path, used in _commands():
    if name != doc.name:
      continue
    assert path.is_file(), f'{doc.name} names {path.relative_to(ROOT)}, which is not there'
    defined = _flags(path)
    unknown = [f for f in used if f not in defined and not (
        f.startswith('no') and f[2:] in defined)]
    assert not unknown, f'{doc.name}: {path.name} has no flags {unknown}'


@pytest.mark.parametrize('doc', DOCS, ids=lambda d: d.name)
def test_every_run_a_doc_names_is_there(doc):
  missing = []
  for path in re.findall(r'(?<![\w/.])runs/[\w./<>{},*-]*[\w/>}*]', _text(doc)):
    if path.startswith('runs/mine') or re.search(r'[<{*]', path):
      continue
    if not (ROOT / path).exists():
      missing.append(path)
  assert not missing, f'{doc.name} names runs that are not in the checkout: {sorted(set(missing))}'
