"""Field data (arrays of the whole data set, not of points or cells) in a .vtu written by
meshio, which reads a ``<FieldData>`` block but writes none (meshio 5.3).

The block goes first in the ``<UnstructuredGrid>`` element, as VTK's XML format places it
(VTK file formats, "XML File Formats": ``<FieldData>`` before the pieces); the arrays are
written as ASCII integers or floats so that the rest of the file, binary and compressed, is
left exactly as meshio wrote it. ParaView shows field arrays in its *Information* panel and in
*Spreadsheet View* (Attribute: Field Data); ``meshio.read(...).field_data`` reads them back.
"""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

_OPEN = b"<UnstructuredGrid>"


def _array(name: str, values) -> str:
    values = np.asarray(values).reshape(-1)
    if np.issubdtype(values.dtype, np.integer):
        kind, text = "Int64", " ".join(str(int(v)) for v in values)
    else:
        kind, text = "Float64", " ".join(repr(float(v)) for v in values)
    return (f'<DataArray type="{kind}" Name={quoteattr(name)} NumberOfTuples="{values.size}" '
            f'format="ascii">{text}</DataArray>')


def insert_field_data(path: Path, field_data: dict) -> None:
    """Add ``field_data`` (name → numbers) to the .vtu at ``path`` (written by meshio)."""
    if not field_data:
        return
    path = Path(path)
    content = path.read_bytes()
    at = content.find(_OPEN)
    if at < 0:
        raise ValueError(f"{path} is not an UnstructuredGrid .vtu")
    block = "<FieldData>" + "".join(_array(k, v) for k, v in field_data.items()) + "</FieldData>"
    at += len(_OPEN)
    path.write_bytes(content[:at] + block.encode() + content[at:])
