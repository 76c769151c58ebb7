"""Sphere–wall contact geometry for analytic walls (planes, finite cylinders).

Conventions match the particle pair loop: the returned unit vector points from the particle
centre towards the wall (from "i" to "j"), the overlap is positive in contact.
"""

import math

from numba import njit

from granum.kernels.codes import WALL_CYLINDER, WALL_PLANE


@njit(cache=True, forceinline=True, error_model="numpy")
def wall_contact(kind, geometry, w, px, py, pz, radius):
    """Overlap, unit normal (particle → wall) and contact point of a sphere with wall ``w``.

    Plane: ``geometry[w, 0:3]`` a point, ``[3:6]`` the unit normal towards the particle side.
    The plane is one-sided: only spheres whose centre lies within one radius behind the surface or
    in front of it touch it.
    Cylinder: ``[0:3]`` a point on the axis, ``[3:6]`` the unit axis, ``[6]`` radius, ``[7:9]``
    the axial extent (lo, hi) measured from the point, ``[9]`` +1 for the inner surface (particles
    inside) or -1 for the outer one. The lateral surface only; the rims are not contact features.
    Returns ``overlap <= 0`` when there is no contact.
    """
    if kind[w] == WALL_PLANE:
        ux = geometry[w, 3]
        uy = geometry[w, 4]
        uz = geometry[w, 5]
        gap = ((px - geometry[w, 0]) * ux + (py - geometry[w, 1]) * uy
               + (pz - geometry[w, 2]) * uz)
        if gap <= -radius:
            return -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        return (radius - gap, -ux, -uy, -uz, px - gap * ux, py - gap * uy, pz - gap * uz)
    if kind[w] == WALL_CYLINDER:
        ax = geometry[w, 3]
        ay = geometry[w, 4]
        az = geometry[w, 5]
        rx = px - geometry[w, 0]
        ry = py - geometry[w, 1]
        rz = pz - geometry[w, 2]
        axial = rx * ax + ry * ay + rz * az
        if axial < geometry[w, 7] or axial > geometry[w, 8]:
            return -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        rx -= axial * ax
        ry -= axial * ay
        rz -= axial * az
        rho = math.sqrt(rx * rx + ry * ry + rz * rz)
        if rho == 0.0:
            return -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        cyl_radius = geometry[w, 6]
        side = geometry[w, 9]
        # inner surface: the wall lies radially outward; outer surface: radially inward.
        overlap = radius - side * (cyl_radius - rho)
        nx = side * rx / rho
        ny = side * ry / rho
        nz = side * rz / rho
        scale = cyl_radius / rho
        cx = geometry[w, 0] + axial * ax + rx * scale
        cy = geometry[w, 1] + axial * ay + ry * scale
        cz = geometry[w, 2] + axial * az + rz * scale
        return overlap, nx, ny, nz, cx, cy, cz
    return -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
