"""A track in local metres: positions, headings and times, resampled, and the wind it shows.

Shared by ``replay`` (scoring a log) and the flight model's checks (scoring a simulated flight
the same way).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from lrta_mav.geo import LocalFrame
from lrta_mav.telemetry.tlog import TIME_JUMP_S, Track


@dataclass(frozen=True)
class LocalTrack:
    """Position samples in a tangent plane.

    Attributes
    ----------
    x_m, y_m : numpy.ndarray
        East / North [m].
    heading_rad : numpy.ndarray
        Vehicle heading (body yaw) [rad, clockwise from North].
    t_s : numpy.ndarray
        Time since the first sample [s] (autopilot clock when sane, else the log clock with
        gaps clipped to 5 s).
    """

    x_m: np.ndarray
    y_m: np.ndarray
    heading_rad: np.ndarray
    t_s: np.ndarray


def relative_time_s(track: Track) -> np.ndarray:
    """Time of every position sample since the first [s] (see :class:`LocalTrack`)."""
    t_rel = track.boot_s - track.boot_s[0]
    d = np.diff(t_rel)
    if np.any(d < 0) or np.any(d > TIME_JUMP_S):
        t_rel = np.concatenate([[0.0], np.cumsum(np.clip(np.diff(track.t_s), 0.0, TIME_JUMP_S))])
    return np.asarray(t_rel, dtype=np.float64)


def local_track(track: Track, frame: LocalFrame) -> LocalTrack:
    """The track's samples in ``frame`` [m], with heading and relative time."""
    ex, ny = frame.to_local(track.lat_deg, track.lon_deg)
    return LocalTrack(np.asarray(ex, dtype=np.float64), np.asarray(ny, dtype=np.float64),
                      track.heading_rad(), relative_time_s(track))


def resample_by_distance(x_m: np.ndarray, y_m: np.ndarray, step_m: float) -> np.ndarray:
    """The polyline ``(x, y)`` resampled every ``step_m`` metres along it, shape (n, 2) [m]."""
    d = np.hypot(np.diff(x_m), np.diff(y_m))
    s = np.concatenate([[0.0], np.cumsum(d)])
    if s[-1] <= 0.0:
        return np.column_stack([x_m[:1], y_m[:1]])
    n = max(2, int(math.ceil(s[-1] / step_m)) + 1)
    q = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(q, s, x_m), np.interp(q, s, y_m)])


@dataclass(frozen=True)
class WindEstimate:
    """A steady wind seen in a track.

    Attributes
    ----------
    speed_m_s : float
        Wind speed [m/s].
    from_deg : float
        Direction the wind blows from, clockwise from true North [deg] (meteorological).
    method : str
        ``WIND`` (the autopilot's own estimate, averaged) or ``ground vs air`` (least-squares
        fit of ground velocity = airspeed * heading unit vector + wind).
    samples : int
        Samples the estimate used.
    airspeed_m_s : float or None
        True airspeed fitted with it [m/s] (``ground vs air`` only).
    """

    speed_m_s: float
    from_deg: float
    method: str
    samples: int
    airspeed_m_s: float | None = None


def estimate_wind(track: Track, window: np.ndarray | None = None) -> WindEstimate | None:
    """The steady wind a track shows (``None`` when it cannot tell).

    With ArduPilot ``WIND`` messages in the log, their mean wind vector. Otherwise the least
    squares fit of ``v_ground = V_air * (cos psi, sin psi) + w`` over the position samples
    (``window``: a boolean mask of them), with ``psi`` the body yaw: three unknowns (``V_air``,
    ``w_n``, ``w_e``), which needs headings spread over more than a straight line (a turn).
    """
    if track.wind:
        a = np.radians([w[2] for w in track.wind])
        sp = np.array([w[3] for w in track.wind])
        # "from" direction: the air moves towards from + 180 deg
        vn, ve = float(np.mean(-sp * np.cos(a))), float(np.mean(-sp * np.sin(a)))
        return WindEstimate(math.hypot(vn, ve), math.degrees(math.atan2(-ve, -vn)) % 360.0, "WIND",
                            len(track.wind))
    sel = np.ones(track.n_samples, dtype=bool) if window is None else window.astype(bool)
    psi = track.heading_rad()[sel]
    vn, ve = track.vn_m_s[sel], track.ve_m_s[sel]
    ok = np.isfinite(psi) & np.isfinite(vn) & np.isfinite(ve) & (np.hypot(vn, ve) > 3.0)
    psi, vn, ve = psi[ok], vn[ok], ve[ok]
    if psi.size < 20:
        return None
    # headings must span a turn, else airspeed and the along-track wind cannot be told apart
    spread = float(np.hypot(np.mean(np.cos(psi)), np.mean(np.sin(psi))))
    if spread > 0.9:
        return None
    n = psi.size
    a_mat = np.zeros((2 * n, 3))
    a_mat[:n, 0], a_mat[:n, 1] = np.cos(psi), 1.0
    a_mat[n:, 0], a_mat[n:, 2] = np.sin(psi), 1.0
    b = np.concatenate([vn, ve])
    sol, *_ = np.linalg.lstsq(a_mat, b, rcond=None)
    va, wn, we = (float(v) for v in sol)
    return WindEstimate(math.hypot(wn, we), math.degrees(math.atan2(-we, -wn)) % 360.0, "ground vs air",
                        int(n), va)
