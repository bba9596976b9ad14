"""WGS-84 latitude/longitude <-> a local East/North tangent plane, via pymap3d.

The plane is the tangent plane of the WGS-84 ellipsoid at an origin (the mission's start):
a point on the ellipsoid maps to the East/North components of its ENU vector from the origin
(pymap3d's ``geodetic2enu``), i.e. an orthographic projection onto the tangent plane. The
inverse finds the point *on the ellipsoid* (height 0) whose projection is the given
East/North pair: pymap3d's ``enu2geodetic`` is called with an Up component chosen so that the
result has height 0 (a short fixed-point iteration, because the plane lies below the
ellipsoid's surface by about ``d^2 / (2 R_earth)``, 31 m at 20 km; dropping Up would move
the point by about 10 cm there).

Over :data:`MAX_LOCAL_RANGE_M` (20 km) the round trip is exact to well under a millimetre and
planar distances differ from geodesic ones by under 2 ppm (``d^3 / (6 R^2)``, 3 cm at 20 km).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pymap3d

#: Farthest a target or waypoint may lie from the origin for the tangent-plane model [m].
MAX_LOCAL_RANGE_M = 20_000.0

_WGS84 = pymap3d.Ellipsoid.from_name("wgs84")


def check_lat_lon(lat_deg: float, lon_deg: float) -> str | None:
    """Return why ``(lat_deg, lon_deg)`` is not a usable position, or ``None`` if it is.

    Latitude must be in [-90, 90] and longitude in [-180, 180] degrees; the poles themselves
    are refused because East/North are undefined there.
    """
    if not (-90.0 <= lat_deg <= 90.0):
        return "latitude must be in [-90, 90] degrees"
    if not (-180.0 <= lon_deg <= 180.0):
        return "longitude must be in [-180, 180] degrees"
    if abs(lat_deg) > 89.9:
        return "latitude within 0.1 degree of a pole is not supported (East/North undefined)"
    return None


@dataclass(frozen=True)
class LocalFrame:
    """A local East/North tangent plane at ``(origin_lat_deg, origin_lon_deg)`` on WGS-84.

    Attributes
    ----------
    origin_lat_deg, origin_lon_deg : float
        Origin of the plane [deg], on the ellipsoid (height 0).
    """

    origin_lat_deg: float
    origin_lon_deg: float

    def to_local(self, lat_deg: float | np.ndarray, lon_deg: float | np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
        """Project positions on the ellipsoid to the plane.

        Parameters
        ----------
        lat_deg, lon_deg : float or array
            Latitude / longitude [deg].

        Returns
        -------
        east_m, north_m : numpy.ndarray
            East / North [m] of the tangent plane (same shape as the input).
        """
        lat = np.asarray(lat_deg, dtype=np.float64)
        lon = np.asarray(lon_deg, dtype=np.float64)
        e, n, _u = pymap3d.geodetic2enu(lat, lon, np.zeros_like(lat), self.origin_lat_deg,
                                        self.origin_lon_deg, 0.0, ell=_WGS84, deg=True)
        return np.asarray(e, dtype=np.float64), np.asarray(n, dtype=np.float64)

    def to_geodetic(self, east_m: float | np.ndarray, north_m: float | np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
        """Map plane coordinates back to latitude/longitude on the ellipsoid.

        Parameters
        ----------
        east_m, north_m : float or array
            East / North [m].

        Returns
        -------
        lat_deg, lon_deg : numpy.ndarray
            Latitude / longitude [deg] of the point on the ellipsoid (height 0) that
            :meth:`to_local` maps to ``(east_m, north_m)``.
        """
        e = np.asarray(east_m, dtype=np.float64)
        n = np.asarray(north_m, dtype=np.float64)
        # Start from the spherical drop of the ellipsoid below the plane, then correct Up by the
        # height error; the Up direction is within d/R_earth of the local vertical, so each
        # iteration shrinks the error by about (d/R_earth)^2: 3 iterations reach 1e-9 m at 20 km.
        u = -(e * e + n * n) / (2.0 * 6_371_000.0)
        lat = lon = e
        for _ in range(4):
            lat, lon, h = pymap3d.enu2geodetic(e, n, u, self.origin_lat_deg, self.origin_lon_deg,
                                               0.0, ell=_WGS84, deg=True)
            u = u - np.asarray(h)
        return np.asarray(lat, dtype=np.float64), np.asarray(lon, dtype=np.float64)

    def distance_from_origin_m(self, lat_deg: float, lon_deg: float) -> float:
        """Planar distance of a position from the origin [m]."""
        e, n = self.to_local(lat_deg, lon_deg)
        return float(np.hypot(e, n))
