"""Combining the orders of several meshes, which occur at different frequencies.

A response is y_c(t) = Re sum_e Y_ec exp(i n_e w0 t) for components c (one for a scalar
such as a DTE, two for a radial bearing force). With integer tooth counts every mesh
frequency is a rational multiple of the input speed, so all n_e are integers over the
base order w0 = gcd of the orders and the signal repeats every 2 pi / w0.

- ``time_peak``: max over one common period of sqrt(sum_c y_c(t)^2), sampled at 16 points
  per shortest period and polished by Newton's method on the sampled maximum (exact to
  round-off for a trigonometric polynomial).
- ``draca2006_sum``: |sum_e Y_ec| per component, combined as sqrt(sum_c |.|^2): the complex
  sum of thesis eq 3.7.19, which adds responses at different frequencies as if they were
  one (what reproduces the thesis' figures; not a physical amplitude).
- ``largest_order``: the largest single-order amplitude sqrt(sum_c |Y_ec|^2).
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

MAX_SAMPLES = 200_000  # per period; beyond it the peak falls back to the sum bound


def base_order(per_rev: list[Fraction]) -> Fraction:
    """Largest w0 (per input revolution) of which every order is an integer multiple."""
    num = 0
    den = 1
    for f in per_rev:
        den = den * f.denominator // math.gcd(den, f.denominator)
    for f in per_rev:
        num = math.gcd(num, int(f * den))
    return Fraction(num, den)


def harmonic_numbers(per_rev: list[Fraction]) -> np.ndarray:
    b = base_order(per_rev)
    return np.array([int(f / b) for f in per_rev])


def largest_order(Y: np.ndarray) -> np.ndarray:
    """Y (n_p, n_e, n_c) -> (n_p,)."""
    return np.sqrt((np.abs(Y) ** 2).sum(axis=2)).max(axis=1)


def draca2006_sum(Y: np.ndarray) -> np.ndarray:
    """Y (n_p, n_e, n_c) -> (n_p,): sqrt(sum_c |sum_e Y_ec|^2) (thesis eq 3.7.19)."""
    # summed along contiguous rows, as numpy sums (pairwise from 8 terms) always did here
    return np.sqrt(np.ascontiguousarray(draca2006_parts(Y)).sum(axis=1))


def draca2006_parts(Y: np.ndarray) -> np.ndarray:
    """Y (n_p, n_e, n_c) -> (n_p, n_c): |sum_e Y_ec|^2, the terms ``draca2006_sum`` adds
    up (each component on its own, so one call serves every group of components)."""
    # the excitations added in order, one slice at a time: what Y.sum(axis=1) does for a
    # middle axis, bit for bit, without its strided reduction (8x faster here); over
    # (n_c, n_p) slices, contiguous when Y is the (n_p, n_e, n_c) view of an (n_e, n_c,
    # n_p) array (geardyn.dynamics.harmonic.modal_response's), the result a (n_p, n_c) view
    Yt = Y.transpose(1, 2, 0)  # (n_e, n_c, n_p)
    total = Yt[0].copy() if Y.shape[1] else np.zeros((Y.shape[2], Y.shape[0]), Y.dtype)
    for k in range(1, Y.shape[1]):
        total += Yt[k]
    return (total.real**2 + total.imag**2).T  # |z|^2 without hypot's square root


def time_peak(Y: np.ndarray, n: np.ndarray, per_period: int = 16, newton: int = 6,
              chunk: int = 4_000_000) -> tuple[np.ndarray, bool]:
    """Peak over time of sqrt(sum_c y_c(t)^2), Y (n_p, n_e, n_c), harmonic numbers n (n_e).

    Returns (peaks (n_p,), exact); exact is False when the common period needs more than
    MAX_SAMPLES samples and the bound sum_e sqrt(sum_c |Y_ec|^2) is returned instead.
    """
    n = np.asarray(n)
    n_p = Y.shape[0]
    samples = max(64, per_period * int(n.max()))
    if samples > MAX_SAMPLES:
        return np.sqrt((np.abs(Y) ** 2).sum(axis=2)).sum(axis=1), False
    theta = np.linspace(0.0, 2.0 * np.pi, samples, endpoint=False)
    E = np.exp(1j * np.outer(n, theta))  # (e, t)
    peaks = np.empty(n_p)
    step = max(1, chunk // (samples * Y.shape[2]))
    for a in range(0, n_p, step):
        Yc = Y[a:a + step]  # (p, e, c)
        y = np.einsum("pec,et->pct", Yc, E).real
        g = (y**2).sum(axis=1)  # (p, t)
        th = theta[np.argmax(g, axis=1)]
        for _ in range(newton):
            ph = np.exp(1j * n[None, :] * th[:, None])  # (p, e)
            y0 = np.einsum("pec,pe->pc", Yc, ph).real
            y1 = np.einsum("pec,pe->pc", Yc, 1j * n[None, :] * ph).real
            y2 = np.einsum("pec,pe->pc", Yc, -(n[None, :] ** 2) * ph).real
            g1 = (y0 * y1).sum(axis=1)
            g2 = (y1 * y1 + y0 * y2).sum(axis=1)
            ok = g2 < 0
            th = np.where(ok, th - np.where(ok, g1 / np.where(ok, g2, 1.0), 0.0), th)
        ph = np.exp(1j * n[None, :] * th[:, None])
        y0 = np.einsum("pec,pe->pc", Yc, ph).real
        peaks[a:a + step] = np.maximum(np.sqrt((y0**2).sum(axis=1)), np.sqrt(g.max(axis=1)))
    return peaks, True
