"""Tangent-plane geodesy: round trip to 1 cm over 20 km and independent reference values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lrta_mav.geo import MAX_LOCAL_RANGE_M, LocalFrame, check_lat_lon

# CMAC (ArduPilot SITL home), a high-latitude site and one on the antimeridian
ORIGINS = [(-35.363261, 149.165230), (69.6496, 18.9560), (0.0, 179.95), (-0.01, -179.99)]

# WGS-84 constants, for the hand-written reference below (independent of pymap3d)
A = 6378137.0
F = 1.0 / 298.257223563
E2 = F * (2.0 - F)


def _ecef(lat_deg: float, lon_deg: float) -> np.ndarray:
    lat, lon = math.radians(lat_deg), math.radians(lon_deg)
    n = A / math.sqrt(1.0 - E2 * math.sin(lat) ** 2)
    return np.array([n * math.cos(lat) * math.cos(lon), n * math.cos(lat) * math.sin(lon),
                     n * (1.0 - E2) * math.sin(lat)])


def _enu_reference(lat0: float, lon0: float, lat: float, lon: float) -> tuple[float, float]:
    d = _ecef(lat, lon) - _ecef(lat0, lon0)
    p, q = math.radians(lat0), math.radians(lon0)
    east = -math.sin(q) * d[0] + math.cos(q) * d[1]
    north = -math.sin(p) * math.cos(q) * d[0] - math.sin(p) * math.sin(q) * d[1] + math.cos(p) * d[2]
    return east, north


@pytest.mark.parametrize("origin", ORIGINS)
def test_round_trip_within_1cm_over_20km(origin: tuple[float, float]) -> None:
    frame = LocalFrame(*origin)
    rng = np.random.default_rng(4)
    r = rng.uniform(0.0, MAX_LOCAL_RANGE_M, 400)
    a = rng.uniform(0.0, 2 * math.pi, 400)
    e, n = r * np.sin(a), r * np.cos(a)
    e = np.append(e, [20_000.0, 0.0, -20_000.0, 0.0, 14_142.1356])
    n = np.append(n, [0.0, 20_000.0, 0.0, -20_000.0, 14_142.1356])
    lat, lon = frame.to_geodetic(e, n)
    e2, n2 = frame.to_local(lat, lon)
    assert float(np.max(np.hypot(e2 - e, n2 - n))) < 0.01
    # and from lat/lon: lat/lon -> plane -> lat/lon, error expressed in metres on the ground
    lat3, lon3 = frame.to_geodetic(*frame.to_local(lat, lon))
    dlat_m = np.abs(lat3 - lat) * 111_000.0
    dlon_m = np.abs(((lon3 - lon + 180.0) % 360.0) - 180.0) * 111_000.0 * np.cos(np.radians(lat))
    assert float(np.max(np.hypot(dlat_m, dlon_m))) < 0.01


@pytest.mark.parametrize("origin", ORIGINS)
def test_matches_hand_written_ecef_enu(origin: tuple[float, float]) -> None:
    frame = LocalFrame(*origin)
    for dlat, dlon in [(0.1, 0.0), (0.0, 0.15), (-0.12, 0.09), (0.05, -0.2)]:
        lat, lon = origin[0] + dlat, origin[1] + dlon
        lon = ((lon + 180.0) % 360.0) - 180.0
        e, n = frame.to_local(lat, lon)
        er, nr = _enu_reference(origin[0], origin[1], lat, lon)
        assert abs(float(e) - er) < 1e-4 and abs(float(n) - nr) < 1e-4


def test_points_lie_on_the_ellipsoid_not_on_the_plane() -> None:
    # 20 km away the plane is ~31 m below the surface; the inverse must land on the ellipsoid,
    # i.e. reproduce the forward projection of a surface point, not drop the Up component.
    frame = LocalFrame(-35.363261, 149.165230)
    lat, lon = frame.to_geodetic(0.0, 20_000.0)
    # a point 20 km north along the surface lies ~0.18 deg north: check the hand reference
    er, nr = _enu_reference(-35.363261, 149.165230, float(lat), float(lon))
    assert abs(er) < 1e-4 and abs(nr - 20_000.0) < 1e-4


def test_against_pyproj_orthographic_and_geodesic() -> None:
    pyproj = pytest.importorskip("pyproj")
    lat0, lon0 = -35.363261, 149.165230
    frame = LocalFrame(lat0, lon0)
    geod = pyproj.Geod(ellps="WGS84")
    az = np.arange(0.0, 360.0, 30.0)
    dist = np.full(az.shape, 20_000.0)
    lon, lat, _ = geod.fwd(np.full(az.shape, lon0), np.full(az.shape, lat0), az, dist)
    e, n = frame.to_local(lat, lon)
    # the tangent-plane projection of a surface point is PROJ's ellipsoidal orthographic projection
    ortho = pyproj.Transformer.from_crs(
        "EPSG:4326", pyproj.CRS.from_proj4(f"+proj=ortho +lat_0={lat0} +lon_0={lon0} +ellps=WGS84"),
        always_xy=True)
    x, y = ortho.transform(lon, lat)
    assert float(np.max(np.hypot(x - e, y - n))) < 0.001
    # planar distance = geodesic distance minus about d^3 / (6 R^2) (3.3 cm at 20 km)
    planar = np.hypot(e, n)
    assert np.all(planar < dist) and np.all(dist - planar < 0.05)
    bearing = np.degrees(np.arctan2(e, n)) % 360.0
    assert float(np.max(np.abs(((bearing - az + 180.0) % 360.0) - 180.0))) < 0.01


def test_check_lat_lon() -> None:
    assert check_lat_lon(-35.0, 149.0) is None
    assert check_lat_lon(91.0, 0.0) is not None
    assert check_lat_lon(0.0, 180.5) is not None
    assert check_lat_lon(89.95, 0.0) is not None
