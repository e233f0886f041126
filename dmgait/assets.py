"""Where the MJCF files are: `xml/` in a checkout, `dmgait/xml/` in a wheel."""

import pathlib

_PACKAGE_DIR = pathlib.Path(__file__).resolve().parent


def _find_xml_dir() -> pathlib.Path:
  for candidate in (_PACKAGE_DIR / 'xml', _PACKAGE_DIR.parent / 'xml'):
    if (candidate / 'hand.xml').is_file():
      return candidate
  raise FileNotFoundError(
      f'dmgait cannot find its MJCF files: neither {_PACKAGE_DIR / "xml"} nor '
      f'{_PACKAGE_DIR.parent / "xml"} holds hand.xml. Reinstall the package.')


XML_DIR = _find_xml_dir()


def path(*parts: str) -> str:
  """Returns the path of an MJCF file under the xml directory."""
  return str(XML_DIR.joinpath(*parts))
