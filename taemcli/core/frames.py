"""The runway frame of DESIGN.md section 4.

Origin at the threshold on the Earth's surface, +x along the landing azimuth, +y to the right of
the centerline.  Over the ~100 km of a terminal area the frame is the local equirectangular
projection about the threshold: north and east distances ``R_E*(phi - phi0)`` and
``R_E*cos(phi0)*(theta - theta0)``, rotated by the runway azimuth.  It is exactly invertible, and
it is the projection that reproduces DESIGN.md's derived figures (start x = -22.63 km,
y = +54.80 km; ALI x = -11.654 km, y = +0.02 km).

Runway array ``rwy`` (floats): ``[lat0_rad, lon0_rad, azimuth_rad, elevation_m, earth_radius_m,
cos(lat0), sin(azimuth), cos(azimuth)]``; the last three are computed once by ``pack_runway``
because the frame conversions run several times per predictor step.
"""

import math

import numpy as np
from numba import njit

RWY_LAT = 0
RWY_LON = 1
RWY_AZ = 2
RWY_ELEV = 3
RWY_RE = 4
RWY_COS_LAT = 5
RWY_SIN_AZ = 6
RWY_COS_AZ = 7


def pack_runway(
    lat_rad: float, lon_rad: float, azimuth_rad: float, elevation_m: float, earth_radius_m: float
) -> np.ndarray:
    """The compiled runway array."""
    return np.array(
        [
            lat_rad,
            lon_rad,
            azimuth_rad,
            elevation_m,
            earth_radius_m,
            math.cos(lat_rad),
            math.sin(azimuth_rad),
            math.cos(azimuth_rad),
        ],
        dtype=np.float64,
    )


@njit(cache=True, error_model="numpy")
def geodetic_to_runway(lat_rad: float, lon_rad: float, rwy: np.ndarray) -> tuple[float, float]:
    """Runway-frame position (x, y) in m of a point at latitude and longitude."""
    re = rwy[RWY_RE]
    north = re * (lat_rad - rwy[RWY_LAT])
    east = re * rwy[RWY_COS_LAT] * (lon_rad - rwy[RWY_LON])
    sa = rwy[RWY_SIN_AZ]
    ca = rwy[RWY_COS_AZ]
    return east * sa + north * ca, east * ca - north * sa


@njit(cache=True, error_model="numpy")
def runway_to_geodetic(x_m: float, y_m: float, rwy: np.ndarray) -> tuple[float, float]:
    """Latitude and longitude (rad) of a runway-frame point; inverse of :func:`geodetic_to_runway`."""
    re = rwy[RWY_RE]
    sa = rwy[RWY_SIN_AZ]
    ca = rwy[RWY_COS_AZ]
    north = x_m * ca - y_m * sa
    east = x_m * sa + y_m * ca
    return rwy[RWY_LAT] + north / re, rwy[RWY_LON] + east / (re * rwy[RWY_COS_LAT])


@njit(cache=True, error_model="numpy")
def runway_velocity(x: np.ndarray, rwy: np.ndarray) -> tuple[float, float]:
    """Runway-frame ground velocity (xdot, ydot) in m/s, the exact time derivative of the frame's
    coordinates along Eq. 2-3 (so that integrated ground distance and frame positions agree)."""
    re = rwy[RWY_RE]
    r = x[0]
    v = x[3]
    vh = v * math.cos(x[4])
    north_dot = re * vh * math.cos(x[5]) / r
    east_dot = re * rwy[RWY_COS_LAT] * vh * math.sin(x[5]) / (r * math.cos(x[2]))
    sa = rwy[RWY_SIN_AZ]
    ca = rwy[RWY_COS_AZ]
    return east_dot * sa + north_dot * ca, east_dot * ca - north_dot * sa


@njit(cache=True, error_model="numpy")
def frame_ground_speed(dxdt: np.ndarray, rwy: np.ndarray) -> float:
    """Speed over the runway frame from a state derivative (the norm of ``runway_velocity``,
    which a rotation leaves unchanged): ``R_E sqrt(phi'^2 + (cos(phi0) theta')^2)``."""
    e = rwy[RWY_COS_LAT] * dxdt[1]
    return rwy[RWY_RE] * math.sqrt(dxdt[2] * dxdt[2] + e * e)


@njit(cache=True, error_model="numpy")
def rk4_ground_distance(work: np.ndarray, dt: float, rwy: np.ndarray) -> float:
    """Ground distance over the runway frame during the RK4 step whose stage derivatives are
    ``work[0:4]`` (as left by ``eom.rk4_step*``): the speed quadrature with the RK4 weights, the
    distance integrated as if it were a seventh state."""
    return (
        dt
        / 6.0
        * (
            frame_ground_speed(work[0], rwy)
            + 2.0 * frame_ground_speed(work[1], rwy)
            + 2.0 * frame_ground_speed(work[2], rwy)
            + frame_ground_speed(work[3], rwy)
        )
    )


@njit(cache=True, error_model="numpy")
def wrap_angle(a: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi
