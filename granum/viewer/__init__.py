"""``granum view RUN_FOLDER``: a local web page showing a run — particles coloured by a
chosen point field with a colour bar, the walls moving with them, a time slider and play, and
the time series beside — for a finished run or one in progress.

Why a small self-written WebGL2 page rather than trame/VTK.js or three.js: granum installs from
PyPI with no Node toolchain, the VTK wheel (which trame's local rendering needs) is several
hundred MB, and a vendored three.js would be ~600 kB of code we neither test nor need. What the
viewer draws is simple: spheres as point-sprite impostors (one draw call for every particle,
the sprite sized from the projection so each sphere covers the pixels of its true radius) and
triangles for walls; about 400 lines of JavaScript do it. The server is Python's standard
library (:mod:`granum.viewer.server`) reading the run's VTK frames with meshio and sending them
as float32 arrays (:mod:`granum.viewer.data`). The page reports what it drew (frame, particle
and triangle counts, the camera's view-projection matrix, the time to the first frame) as data
attributes of its ``#status`` element, which the browser tests read.
"""

from .server import make_server, serve, start

__all__ = ["make_server", "serve", "start"]
