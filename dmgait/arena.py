"""The arena: a table under the palm, a light and the two cameras."""

from dm_control import composer

from dmgait import assets


class Arena(composer.Arena):
  """The world the hand and the object are attached to (`xml/arena.xml`)."""

  def _build(self, name='arena'):
    super()._build(name=name, xml_path=assets.path('arena.xml'))

  @property
  def table(self):
    return self._mjcf_root.find('geom', 'table')
